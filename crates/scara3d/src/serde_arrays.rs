//! Fixed-length arrays of numbers in job files, read with their length checked.
//!
//! serde's `[f64; N]` reads the first N elements of an array and leaves the rest to
//! the format, and toml ignores them: `tool = [0.02, 0.0, 0.05]` (meant as dx, dy,
//! dz) was read as `[0.02, 0.0]`, the height offset silently dropped (found by
//! review). These read the whole array and refuse any other length, with the same
//! message as a short array: "invalid length 3, expected an array of length 2".

use serde::de::{Deserialize, Deserializer, Error};

/// The elements of `v` as an array of exactly `N`, else serde's invalid-length error.
fn exact<E: Error, const N: usize>(v: Vec<f64>) -> Result<[f64; N], E> {
    let len = v.len();
    <[f64; N]>::try_from(v)
        .map_err(|_| E::invalid_length(len, &format!("an array of length {N}").as_str()))
}

/// `Option<[f64; N]>` whose array must have exactly N numbers (`#[serde(default,
/// deserialize_with = "crate::serde_arrays::option")]`).
pub(crate) fn option<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<[f64; N]>, D::Error> {
    Option::<Vec<f64>>::deserialize(d)?.map(exact).transpose()
}

/// `Option<Vec<[f64; N]>>` (a list of points) whose every array must have exactly N
/// numbers.
pub(crate) fn option_list<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<Vec<[f64; N]>>, D::Error> {
    let Some(list) = Option::<Vec<Vec<f64>>>::deserialize(d)? else {
        return Ok(None);
    };
    list.into_iter()
        .enumerate()
        .map(|(i, v)| {
            let len = v.len();
            <[f64; N]>::try_from(v).map_err(|_| {
                D::Error::invalid_length(
                    len,
                    &format!("an array of length {N} (item {i} of the list, counted from 0)")
                        .as_str(),
                )
            })
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}
