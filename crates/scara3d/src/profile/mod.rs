//! Motion profiles: rest-to-rest laws s(t) on the arc length.

mod traits;

pub use traits::{Profile, ProfilePeaks, ProfileSample};
