//! `plan`, `check` (planner work in progress).
use crate::Failure;

/// Arguments of `plan`.
#[derive(Debug, clap::Args)]
pub(crate) struct PlanArgs {}
/// Arguments of `check`.
#[derive(Debug, clap::Args)]
pub(crate) struct CheckArgs {}

pub(crate) fn plan(_a: PlanArgs) -> Result<(), Failure> {
    Err(Failure::usage("plan: not built yet"))
}
pub(crate) fn check(_a: CheckArgs) -> Result<(), Failure> {
    Err(Failure::usage("check: not built yet"))
}
