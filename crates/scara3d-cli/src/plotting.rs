//! `plot` (work in progress).
use crate::Failure;

/// Arguments of `plot`.
#[derive(Debug, clap::Args)]
pub(crate) struct PlotArgs {}

pub(crate) fn plot(_a: PlotArgs) -> Result<(), Failure> {
    Err(Failure::usage("plot: not built yet"))
}
