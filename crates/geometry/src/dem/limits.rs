//! What a DEM file may claim before anything is allocated for it: a grid of at most
//! [`MAX_DEM_NODES`] nodes (its rows × columns multiplied without overflow), read from a regular
//! file of at most [`MAX_DEM_FILE_BYTES`]. A header that claims more, a device or a pipe given as
//! a DEM, is refused with the file's name instead of exhausting memory or reading forever.

use crate::error::GeometryError;
use std::path::Path;

/// The most nodes a DEM may have: 64 Mi nodes, 512 MiB of heights and about four times that for
/// the spline's coefficients; a 1 cm grid over 80 m × 80 m is 64 Mi.
pub const MAX_DEM_NODES: usize = 1 << 26;

/// The largest DEM file read: 2 GiB, more than an ASCII grid of [`MAX_DEM_NODES`] needs.
pub const MAX_DEM_FILE_BYTES: u64 = 1 << 31;

/// `nx · ny` if the product neither overflows nor exceeds [`MAX_DEM_NODES`].
pub(crate) fn checked_nodes(name: &str, nx: usize, ny: usize) -> Result<usize, GeometryError> {
    match nx.checked_mul(ny) {
        Some(n) if n <= MAX_DEM_NODES => Ok(n),
        _ => Err(GeometryError::Elevation {
            path: name.to_string(),
            reason: format!(
                "the file claims {nx} x {ny} nodes, more than the {MAX_DEM_NODES} a DEM may have"
            ),
        }),
    }
}

/// Refuses anything but a regular file of at most [`MAX_DEM_FILE_BYTES`] (a device such as
/// `/dev/zero`, a pipe, a folder), before it is opened for reading.
pub(crate) fn check_regular_file(path: &Path) -> Result<(), GeometryError> {
    let fail = |reason: String| GeometryError::Elevation {
        path: path.display().to_string(),
        reason,
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    if !meta.is_file() {
        return Err(fail("not a regular file (a device, pipe or folder)".into()));
    }
    if meta.len() > MAX_DEM_FILE_BYTES {
        return Err(fail(format!(
            "{} bytes, more than the {MAX_DEM_FILE_BYTES} a DEM file may have",
            meta.len()
        )));
    }
    Ok(())
}
