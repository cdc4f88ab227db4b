//! `serialink sample`: a dataset of N random states and the quantities `--compute` asks for,
//! streamed chunk by chunk (memory independent of N).
//!
//! Every row draws, from one SplitMix64 stream seeded with `--seed`, q uniform inside the
//! joint limits (revolute joints without limits in [−π, π], prismatic ones in [0, 1] m), then
//! q̇ uniform in [−1, 1] rad/s (m/s), q̈ in [−1, 1] rad/s² (m/s²) and τ_in in [−1, 1] N·m (N)
//! per joint; all four are drawn for every row, so a seed gives the same states whatever is
//! computed. The table holds all four blocks (4n columns, the same for every `--compute`, so
//! that `batch` reads a `.npy` table back by its column count), then the computed columns.

use std::path::{Path, PathBuf};

use batch::BatchModel;
use dh_model::{JointType, Robot};
use linalg::SplitMix64;

use crate::args::{require_dense_size, use_threads};
use crate::cli::SampleArgs;
use crate::error::CliError;
use crate::outfile::{Target, check_outputs, resolve};
use crate::table::{Format, column_names, format_of, parse_compute, write_table};

/// The fewest bytes a table of `rows` rows of `columns` values can take: 8 a value in a
/// `.npy`, 2 in a CSV (a digit and its separator; a drawn or computed value takes about 20).
fn least_bytes(format: Format, rows: u64, columns: usize) -> u128 {
    let per_value = match format {
        Format::Npy => 8,
        Format::Csv => 2,
    };
    u128::from(rows).saturating_mul(columns as u128).saturating_mul(per_value)
}

/// What the file system that a new file `target` (a resolved path) will be written to says
/// of its room: the nearest existing folder's file system.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Room {
    /// Bytes free to this user.
    Free(u128),
    /// A file system without storage (no blocks at all: `/proc`, `/sys`), at the folder.
    Virtual(PathBuf),
    /// A read-only file system, at the folder.
    ReadOnly(PathBuf),
    /// The platform does not tell.
    Unknown,
}

#[cfg(unix)]
fn room(target: &Path) -> Room {
    use nix::sys::statvfs::{FsFlags, statvfs};
    let dir = target.parent().and_then(|p| p.ancestors().find(|d| d.is_dir())).unwrap_or(Path::new("."));
    let Ok(st) = statvfs(dir) else { return Room::Unknown };
    if st.blocks() == 0 {
        Room::Virtual(dir.to_path_buf())
    } else if st.flags().contains(FsFlags::ST_RDONLY) {
        Room::ReadOnly(dir.to_path_buf())
    } else {
        Room::Free(u128::from(st.blocks_available()) * u128::from(st.fragment_size()))
    }
}

#[cfg(not(unix))]
fn room(_target: &Path) -> Room {
    Room::Unknown
}

/// Refuses a sample whose table cannot fit on the output's file system, before a byte is
/// written (a typo such as `--n 1000000000000` would otherwise fill the disk), and an output
/// on a file system that stores nothing or is read-only. A device or a pipe (`/dev/null`, a
/// link to it) takes what it is given: no check.
fn check_room(output: &Path, format: Format, rows: u64, columns: usize) -> Result<(), CliError> {
    let Target::File(target) = resolve(output)? else { return Ok(()) };
    let need = least_bytes(format, rows, columns);
    let refused = |reason: String| CliError::OutputPath { path: output.display().to_string(), reason };
    match room(&target) {
        Room::Free(free) if need > free => Err(CliError::Usage(format!(
            "a sample of {rows} rows of {columns} columns takes at least {} in this format, and the file system of \
             `{}` has {} free; ask for fewer rows (--n) or write elsewhere",
            bytes_text(need),
            output.display(),
            bytes_text(free)
        ))),
        Room::Virtual(dir) => Err(refused(format!(
            "is on the file system of `{}`, a virtual one that stores no files (such as /proc or /sys); write to a \
             folder on a disk",
            dir.display()
        ))),
        Room::ReadOnly(dir) => {
            Err(refused(format!("is on the file system of `{}`, which is mounted read-only", dir.display())))
        }
        Room::Free(_) | Room::Unknown => Ok(()),
    }
}

/// `b` bytes in a unit a reader takes in at a glance (kB, MB, … powers of 1000).
fn bytes_text(b: u128) -> String {
    let units = ["bytes", "kB", "MB", "GB", "TB", "PB", "EB", "ZB", "YB"];
    let (mut v, mut i) = (b as f64, 0);
    while v >= 1000.0 && i + 1 < units.len() {
        v /= 1000.0;
        i += 1;
    }
    if i == 0 { format!("{b} bytes") } else { format!("{v:.1} {}", units[i]) }
}

/// One random state: q inside the limits, q̇, q̈, τ_in in [−1, 1].
fn draw(robot: &Robot, rng: &mut SplitMix64, r: batch::StateRowMut<'_>) {
    for (x, j) in r.q.iter_mut().zip(robot.joints()) {
        *x = match (j.qlim(), j.kind()) {
            (Some([lo, hi]), _) => rng.uniform(lo, hi),
            (None, JointType::Revolute) => rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
            (None, JointType::Prismatic) => rng.uniform(0.0, 1.0),
        };
    }
    for v in [r.qd, r.qdd, r.tau] {
        for x in v.iter_mut() {
            *x = rng.uniform(-1.0, 1.0);
        }
    }
}

/// `serialink sample`.
///
/// # Errors
/// Bad arguments or robot (exit code 2), a result that overflows, a write error.
pub fn run(a: &SampleArgs) -> Result<(), CliError> {
    let robot = a.robot.load()?;
    let what = parse_compute(&a.compute)?;
    if what.mass || what.tau_derivatives || what.qdd_derivatives {
        require_dense_size("sample --compute M, dtau or dqdd", &robot)?;
    }
    let output = Path::new(&a.output);
    let format = format_of("output", output)?;
    check_outputs(a.robot.file(), &[("output", output)])?;
    let n = robot.dof();
    let blocks = [true; 4];
    let names = column_names(n, blocks, what);
    check_room(output, format, a.n, names.len())?;
    use_threads(a.threads)?;
    let model = BatchModel::new(&robot).map_err(|e| CliError::algorithm("sample", e))?;
    let mut rng = SplitMix64::new(a.seed);
    let mut left = a.n;
    write_table(&model, what, output, format, &names, blocks, a.n, |chunk| {
        while left > 0 {
            let Some(r) = chunk.push() else { break };
            draw(&robot, &mut rng, r);
            left -= 1;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_at_a_glance() {
        assert_eq!(bytes_text(999), "999 bytes");
        assert_eq!(bytes_text(1_500), "1.5 kB");
        assert_eq!(bytes_text(2_000_000_000_000), "2.0 TB");
        assert_eq!(least_bytes(Format::Npy, 10, 3), 240);
        assert_eq!(least_bytes(Format::Csv, u64::MAX, 3), u128::from(u64::MAX) * 6);
        assert_eq!(least_bytes(Format::Csv, u64::MAX, usize::MAX), u128::MAX);
    }

    #[cfg(unix)]
    #[test]
    fn devices_take_any_size_and_virtual_file_systems_are_named() {
        let dir = std::env::temp_dir().join(format!("serialink-room-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // a link to /dev/null is written in place: no disk to fill, however many rows
        let null = dir.join("null.csv");
        let _ = std::fs::remove_file(&null);
        std::os::unix::fs::symlink("/dev/null", &null).unwrap();
        check_room(&null, Format::Csv, u64::MAX, 100).unwrap();
        check_room(Path::new("/dev/null"), Format::Npy, u64::MAX, 100).unwrap();
        // a file on a disk: more than any disk holds
        let e = check_room(&dir.join("big.csv"), Format::Csv, u64::MAX, 100).unwrap_err().to_string();
        assert!(e.contains("ask for fewer rows"), "{e}");
        if Path::new("/proc/self").exists() {
            let e = check_room(Path::new("/proc/x.csv"), Format::Csv, 10, 3).unwrap_err().to_string();
            assert!(e.contains("virtual") && !e.contains("0 bytes free"), "{e}");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
