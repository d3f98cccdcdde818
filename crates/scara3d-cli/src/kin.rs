//! `ik`, `fk`, `jacobian` (kinematics work in progress).
use crate::Failure;

/// Arguments of `ik`.
#[derive(Debug, clap::Args)]
pub(crate) struct IkArgs {}
/// Arguments of `fk`.
#[derive(Debug, clap::Args)]
pub(crate) struct FkArgs {}
/// Arguments of `jacobian`.
#[derive(Debug, clap::Args)]
pub(crate) struct JacobianArgs {}

pub(crate) fn ik(_a: IkArgs) -> Result<(), Failure> {
    Err(Failure::usage("ik: not built yet"))
}
pub(crate) fn fk(_a: FkArgs) -> Result<(), Failure> {
    Err(Failure::usage("fk: not built yet"))
}
pub(crate) fn jacobian(_a: JacobianArgs) -> Result<(), Failure> {
    Err(Failure::usage("jacobian: not built yet"))
}
