//! Output files: which paths a command may write, and writing them atomically.
//!
//! Every file a command writes (CSV, SVG, PNG, `report.md`) goes through [`write_atomic`],
//! [`write_atomic_with`] or, for a file streamed while a computation runs, [`AtomicFile`]:
//! the bytes go to a temporary file in the same folder, which is renamed over the target
//! only once it is complete, so an interrupted run never leaves a half-written file where a
//! good one was. The temporary files alive at any moment are listed ([`remove_unfinished`]),
//! so that an interrupted run (Ctrl-C, SIGTERM, SIGHUP: `main`'s handler) removes them
//! before it exits instead of leaving a hidden, possibly huge file behind. Before a command
//! computes anything it checks its outputs with
//! [`check_outputs`]: no output may be the robot file it reads, and no two outputs may share
//! a path.
//!
//! Paths are compared as the file system resolves them ([`resolve`]): the canonical path of
//! an existing file, and the canonical parent folder joined with the file name for a file that
//! does not exist yet. A path that is a symbolic link is refused (nothing is ever written
//! through a link), unless the link leads to a device or a pipe (`/dev/stdout`,
//! `/dev/null`), which is written directly: such a file cannot be replaced atomically.

use std::ffi::OsString;
use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard};

use crate::error::CliError;

/// Where an output path leads.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// A regular file, existing or to be created, written by rename: its resolved path.
    File(PathBuf),
    /// A device or pipe (`/dev/null`, `/dev/stdout`), written in place: the path as given.
    Special(PathBuf),
}

impl Target {
    /// The path that identifies the target (for comparisons).
    #[must_use]
    pub fn path(&self) -> &Path {
        match self {
            Target::File(p) | Target::Special(p) => p,
        }
    }
}

fn path_error(path: &Path, reason: impl Into<String>) -> CliError {
    CliError::OutputPath { path: path.display().to_string(), reason: reason.into() }
}

/// `path` made absolute without touching the file system.
fn absolute(path: &Path) -> io::Result<PathBuf> {
    if path.is_absolute() { Ok(path.to_path_buf()) } else { Ok(std::env::current_dir()?.join(path)) }
}

/// The canonical form of `path`, which need not exist: its deepest existing ancestor is
/// canonicalised (resolving links) and the components that do not exist yet are appended,
/// with `.` dropped and `..` applied lexically (a folder that does not exist is no link).
fn canonical_of_new(path: &Path) -> io::Result<PathBuf> {
    let abs = absolute(path)?;
    let mut existing = abs.as_path();
    let mut rest: Vec<OsString> = Vec::new();
    while std::fs::symlink_metadata(existing).is_err() {
        // the last component (a name, `.` or `..`) does not exist: keep it for later
        match (existing.parent(), existing.components().next_back()) {
            (Some(parent), Some(last)) => {
                rest.push(last.as_os_str().to_os_string());
                existing = parent;
            }
            // the root: let canonicalize report it
            _ => break,
        }
    }
    let mut out = std::fs::canonicalize(existing)?;
    for name in rest.iter().rev() {
        match Path::new(name).components().next() {
            Some(Component::ParentDir) => {
                out.pop();
            }
            Some(Component::CurDir) | None => {}
            Some(_) => out.push(name),
        }
    }
    Ok(out)
}

/// Whether the text of `path` names a folder whatever is there: it ends in a path separator,
/// `/.` or `/..` (or is `.` or `..`). The file system resolves `l.toml/` through the link
/// `l.toml`, and `Path` drops the trailing separator, so without this check such a path
/// would pass the link and `--force` checks as `l.toml` and then replace the link.
#[must_use]
pub fn names_a_folder(path: &Path) -> bool {
    let bytes = path.as_os_str().as_encoded_bytes();
    let last = bytes.rsplit(|&b| b == b'/' || (cfg!(windows) && b == b'\\')).next().unwrap_or(bytes);
    matches!(last, b"" | b"." | b"..")
}

/// An OS error in the words of a sentence: `permission denied`, `no space left on the
/// device`, without the error number; other errors in the platform's words, lower-cased.
#[must_use]
pub fn os_words(e: &io::Error) -> String {
    match e.kind() {
        io::ErrorKind::NotFound => "no such file or folder".into(),
        io::ErrorKind::PermissionDenied => "permission denied".into(),
        io::ErrorKind::NotADirectory => "a part of the path is not a folder".into(),
        io::ErrorKind::IsADirectory => "it is a folder".into(),
        io::ErrorKind::ReadOnlyFilesystem => "the file system is read-only".into(),
        io::ErrorKind::StorageFull => "no space left on the device".into(),
        io::ErrorKind::QuotaExceeded => "the disk quota is exceeded".into(),
        io::ErrorKind::FileTooLarge => "the file is too large for the file system".into(),
        io::ErrorKind::CrossesDevices => "the temporary file and the target are on different file systems".into(),
        _ => {
            let text = e.to_string();
            // `Too many open files (os error 24)` → `too many open files`
            let text = text.split(" (os error").next().unwrap_or(&text);
            let mut chars = text.chars();
            chars.next().map(|c| c.to_lowercase().chain(chars).collect()).unwrap_or_default()
        }
    }
}

/// The reason a path `path` whose lookup failed with `e` cannot be written to: for a path
/// through a file (`f/o.toml` where `f` is a file), the file that is no folder.
fn lookup_reason(path: &Path, e: &io::Error) -> String {
    if e.kind() == io::ErrorKind::NotADirectory {
        let blocking = path.ancestors().skip(1).find(|a| {
            !a.as_os_str().is_empty() && std::fs::symlink_metadata(a).is_ok_and(|m| !m.is_dir() && !m.is_symlink())
        });
        if let Some(f) = blocking {
            return format!("is inside `{}`, which is a file, not a folder", f.display());
        }
    }
    format!("cannot be looked up: {}", os_words(e))
}

/// Where `path` leads (see the module doc).
///
/// # Errors
/// [`CliError::OutputPath`] for a folder (also a path whose text ends in `/`, `/.` or `/..`:
/// [`names_a_folder`]), a symbolic link to anything but a device or pipe (dangling links
/// included), a path through a file, or a path whose folder cannot be resolved.
pub fn resolve(path: &Path) -> Result<Target, CliError> {
    if path.as_os_str().is_empty() {
        return Err(path_error(path, "is an empty path"));
    }
    if names_a_folder(path) {
        return Err(path_error(path, "names a folder (it ends in a path separator, `.` or `..`); give a file name"));
    }
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => canonical_of_new(path).map(Target::File).map_err(|e| {
            path_error(path, format!("cannot be written: its folder cannot be resolved ({})", os_words(&e)))
        }),
        Err(e) => Err(path_error(path, lookup_reason(path, &e))),
        Ok(m) if m.file_type().is_symlink() => match std::fs::metadata(path) {
            Ok(t) if !t.is_file() && !t.is_dir() => {
                Ok(Target::Special(absolute(path).unwrap_or_else(|_| path.to_path_buf())))
            }
            _ => Err(path_error(
                path,
                "is a symbolic link; serialink never writes through a link: give the path of the file itself",
            )),
        },
        Ok(m) if m.is_dir() => Err(path_error(path, "is a folder, not a file")),
        Ok(m) if m.is_file() => std::fs::canonicalize(path)
            .map(Target::File)
            .map_err(|e| path_error(path, format!("cannot be resolved: {}", os_words(&e)))),
        Ok(_) => Ok(Target::Special(std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()))),
    }
}

/// Checks a command's outputs before it computes anything: each output is a path
/// [`resolve`] accepts, none is the robot file `input` the command reads (when the robot is a
/// file), and no two of them lead to the same file. `outputs` pairs each path with its flag
/// (without dashes), for the message.
///
/// # Errors
/// [`CliError::OutputPath`], [`CliError::OutputIsInput`] or [`CliError::SameOutput`].
pub fn check_outputs(input: Option<&Path>, outputs: &[(&'static str, &Path)]) -> Result<(), CliError> {
    let input = input.and_then(|p| std::fs::canonicalize(p).ok());
    let mut seen: Vec<(&'static str, Target)> = Vec::new();
    for &(flag, path) in outputs {
        let target = resolve(path)?;
        if input.as_deref() == Some(target.path()) {
            return Err(CliError::OutputIsInput { flag, path: path.display().to_string() });
        }
        if let Some((first, _)) = seen.iter().find(|(_, t)| t.path() == target.path()) {
            return Err(CliError::SameOutput { first, second: flag, path: path.display().to_string() });
        }
        seen.push((flag, target));
    }
    Ok(())
}

/// [`check_outputs`] of a command that writes a data file (`data`: its flag and path, if
/// given) and a figure (`--plot`, if given), the figure's name checked by
/// [`check_figure_path`](crate::args::check_figure_path) too.
///
/// # Errors
/// As [`check_outputs`] and [`check_figure_path`](crate::args::check_figure_path).
pub fn check_data_and_plot(
    input: Option<&Path>,
    data: (&'static str, Option<&Path>),
    plot: Option<&Path>,
) -> Result<(), CliError> {
    let outputs: Vec<(&'static str, &Path)> =
        [data, ("plot", plot)].into_iter().filter_map(|(flag, p)| p.map(|p| (flag, p))).collect();
    check_outputs(input, &outputs)?;
    if let Some(plot) = plot {
        crate::args::check_figure_path("plot", plot)?;
    }
    Ok(())
}

/// A counter that makes temporary names unique within the process.
static TEMP_COUNTER: AtomicUsize = AtomicUsize::new(0);

/// The temporary files of the [`AtomicFile`]s not yet committed or dropped. A file is created
/// and listed under this lock, and leaves the list when it is renamed or removed, under it
/// too, so [`remove_unfinished`] never misses one nor races a rename.
static UNFINISHED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The list of unfinished temporary files (a panic elsewhere while holding it leaves a list
/// that is still valid).
fn unfinished() -> MutexGuard<'static, Vec<PathBuf>> {
    UNFINISHED.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Removes the temporary file of every output still being written and returns how many
/// there were; an output that is being renamed over its target finishes first. Called by
/// the signal handler just before the process exits: the lock stays held, so no output is
/// created or committed after this.
pub fn remove_unfinished() -> usize {
    let mut list = unfinished();
    let n = list.len();
    for temp in list.drain(..) {
        let _ = std::fs::remove_file(temp);
    }
    // the process exits while holding the list: nothing can start writing again
    std::mem::forget(list);
    n
}

/// A file being written: bytes go to a temporary file next to the target, which
/// [`commit`](Self::commit) renames over it. Dropped without a commit (an error, a
/// computation that failed), the temporary file is removed and the target is untouched.
#[derive(Debug)]
pub struct AtomicFile {
    /// The path as given (for messages).
    shown: String,
    /// The file renamed over at commit (`None`: a device written in place).
    target: Option<PathBuf>,
    /// The temporary file, until it is renamed.
    temp: Option<PathBuf>,
    /// The folders `create` made for it, deepest first: removed again (when still empty) if
    /// the file is dropped without a commit.
    made: Vec<PathBuf>,
    out: BufWriter<File>,
}

impl AtomicFile {
    /// Starts writing `path`: resolves it, creates its missing folders and a fresh temporary
    /// file beside it (never opening an existing file, so never following a link).
    ///
    /// # Errors
    /// Those of [`resolve`], and [`CliError::Write`] if the folder or the file cannot be made.
    pub fn create(path: &Path) -> Result<Self, CliError> {
        let shown = path.display().to_string();
        let err = |e: io::Error| CliError::Write { path: shown.clone(), message: os_words(&e) };
        match resolve(path)? {
            Target::Special(p) => {
                let file = OpenOptions::new().write(true).open(&p).map_err(err)?;
                Ok(Self { shown, target: None, temp: None, made: Vec::new(), out: BufWriter::new(file) })
            }
            Target::File(target) => {
                let dir = target.parent().ok_or_else(|| path_error(path, "has no folder"))?.to_path_buf();
                let mut made =
                    MadeFolders(dir.ancestors().take_while(|d| !d.exists()).map(Path::to_path_buf).collect());
                if let Err(e) = std::fs::create_dir_all(&dir) {
                    made.remove_made();
                    return Err(err(e));
                }
                let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                let (file, temp) = loop {
                    let k = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
                    let temp = dir.join(format!(".{name}.{}-{k}.serialink-tmp", std::process::id()));
                    // created and listed under the lock: an interrupt sees both or neither
                    let mut list = unfinished();
                    match OpenOptions::new().write(true).create_new(true).open(&temp) {
                        Ok(f) => {
                            list.push(temp.clone());
                            break (f, temp);
                        }
                        Err(e) if e.kind() == io::ErrorKind::AlreadyExists && k < 1_000_000 => {}
                        Err(e) => {
                            drop(list);
                            made.remove_made();
                            return Err(err(e));
                        }
                    }
                };
                Ok(Self { shown, target: Some(target), temp: Some(temp), made: made.0, out: BufWriter::new(file) })
            }
        }
    }

    /// The writer of the file's contents.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.out
    }

    /// A write error on this file, naming it.
    #[must_use]
    pub fn error(&self, e: &io::Error) -> CliError {
        CliError::Write { path: self.shown.clone(), message: os_words(e) }
    }

    /// Finishes the file: flushes it to disk and renames it over the target (keeping the
    /// permissions of the file it replaces).
    ///
    /// # Errors
    /// [`CliError::Write`] if flushing or renaming fails (the target is then untouched).
    pub fn commit(mut self) -> Result<(), CliError> {
        self.out.flush().map_err(|e| self.error(&e))?;
        let (Some(target), Some(temp)) = (self.target.clone(), self.temp.clone()) else { return Ok(()) };
        let file = self.out.get_ref();
        file.sync_all().map_err(|e| self.error(&e))?;
        if let Ok(m) = std::fs::metadata(&target) {
            let _ = file.set_permissions(m.permissions());
        }
        let mut list = unfinished();
        std::fs::rename(&temp, &target).map_err(|e| self.error(&e))?;
        list.retain(|p| *p != temp);
        self.temp = None;
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(temp) = self.temp.take() {
            let mut list = unfinished();
            let _ = std::fs::remove_file(&temp);
            list.retain(|p| *p != temp);
            drop(list);
            MadeFolders(std::mem::take(&mut self.made)).remove_made();
        }
    }
}

/// Folders made for an output, deepest first.
struct MadeFolders(Vec<PathBuf>);

impl MadeFolders {
    /// Removes the folders that are still empty, deepest first (one that now holds anything
    /// stays, and so do the folders above it; one not made after all is passed over).
    fn remove_made(&mut self) {
        for d in self.0.drain(..) {
            match std::fs::remove_dir(&d) {
                Ok(()) => {}
                Err(e) if e.kind() == io::ErrorKind::NotFound => {}
                Err(_) => break,
            }
        }
    }
}

/// Writes `path` atomically with what `fill` writes (see [`AtomicFile`]).
///
/// # Errors
/// Those of [`AtomicFile::create`] and [`AtomicFile::commit`], and [`CliError::Write`] when
/// `fill` fails.
pub fn write_atomic_with(path: &Path, fill: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<(), CliError> {
    let mut file = AtomicFile::create(path)?;
    fill(file.writer()).map_err(|e| file.error(&e))?;
    file.commit()
}

/// Writes `bytes` to `path` atomically (see [`AtomicFile`]); creates missing folders.
///
/// # Errors
/// As [`write_atomic_with`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Prepares the demo's output folder `dir`: a folder that does not exist is created; an
/// existing one must be empty, or, with `force`, hold nothing but regular files and folders
/// (no symbolic links, devices or pipes: the demo then replaces only the files it names and
/// leaves the rest alone). `dir` itself must not be a symbolic link (to a folder, or
/// dangling), with or without `force`; it is looked at without its trailing slashes and `.`
/// components, through which the system would follow the link.
///
/// # Errors
/// [`CliError::OutputPath`] for a link, a path that is not a folder, a non-empty folder
/// without `force`, or one that holds a link or a special file; [`CliError::Write`] when it
/// cannot be created or read.
pub fn prepare_fresh_dir(dir: &Path, force: bool) -> Result<(), CliError> {
    if dir.as_os_str().is_empty() {
        return Err(path_error(dir, "is an empty path"));
    }
    let named: PathBuf = dir.components().collect();
    if std::fs::symlink_metadata(&named).is_ok_and(|m| m.file_type().is_symlink()) {
        return Err(path_error(
            dir,
            "is a symbolic link; the demo never writes through a link: give the folder itself",
        ));
    }
    let shown = dir.display().to_string();
    let err = |e: io::Error| CliError::Write { path: shown.clone(), message: os_words(&e) };
    match std::fs::metadata(dir) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return std::fs::create_dir_all(dir).map_err(err);
        }
        Err(e) => return Err(err(e)),
        Ok(m) if !m.is_dir() => return Err(path_error(dir, "exists and is not a folder")),
        Ok(_) => {}
    }
    let mut entries: Vec<(String, std::fs::FileType)> = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(err)? {
        let entry = entry.map_err(err)?;
        let kind = entry.file_type().map_err(err)?;
        entries.push((entry.file_name().to_string_lossy().into_owned(), kind));
    }
    if entries.is_empty() {
        return Ok(());
    }
    entries.sort_by(|a, b| a.0.cmp(&b.0));
    if !force {
        let first = &entries[0].0;
        return Err(path_error(
            dir,
            format!(
                "is not empty ({} entr{}, e.g. `{first}`): the demo writes into a new or empty folder; \
                 pass --force to replace the files it writes there (other files are left alone)",
                entries.len(),
                if entries.len() == 1 { "y" } else { "ies" }
            ),
        ));
    }
    if let Some((name, _)) = entries.iter().find(|(_, k)| !k.is_file() && !k.is_dir()) {
        return Err(path_error(
            dir,
            format!(
                "holds `{name}`, a symbolic link or special file: the demo never writes through one; \
                 remove it or choose another folder"
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("serialink-outfile-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_new_file_resolves_through_its_existing_folder() {
        let d = scratch("new");
        let canon = std::fs::canonicalize(&d).unwrap();
        assert_eq!(resolve(&d.join("a.csv")).unwrap(), Target::File(canon.join("a.csv")));
        assert_eq!(resolve(&d.join("x/../b/./c.svg")).unwrap(), Target::File(canon.join("b/c.svg")));
        assert!(resolve(&d).is_err(), "a folder is no output");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_trailing_separator_dot_or_dot_dot_names_a_folder() {
        for p in ["l.toml/", "l.toml//", "a/l.csv/.", "a/..", ".", "..", "/"] {
            assert!(names_a_folder(Path::new(p)), "{p}");
        }
        for p in ["l.toml", "a/b.csv", "./x.svg", "../x.png", ".hidden", "a/..b"] {
            assert!(!names_a_folder(Path::new(p)), "{p}");
        }
        assert_eq!(os_words(&io::Error::from_raw_os_error(20)), "a part of the path is not a folder");
        assert_eq!(os_words(&io::Error::other("Too many open files (os error 24)")), "too many open files");
    }

    #[test]
    fn written_files_replace_the_target_and_leave_no_temporary() {
        let d = scratch("write");
        let p = d.join("sub/out.txt");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "two");
        let failed = write_atomic_with(&p, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("interrupted"))
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "two", "a failed write leaves the old file");
        assert_eq!(std::fs::read_dir(d.join("sub")).unwrap().count(), 1, "no temporary file left");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[cfg(unix)]
    #[test]
    fn links_are_refused_but_devices_are_written() {
        let d = scratch("links");
        std::fs::write(d.join("real.txt"), "keep").unwrap();
        std::os::unix::fs::symlink(d.join("real.txt"), d.join("link.txt")).unwrap();
        assert!(matches!(resolve(&d.join("link.txt")), Err(CliError::OutputPath { .. })));
        assert!(write_atomic(&d.join("link.txt"), b"x").is_err());
        assert_eq!(std::fs::read_to_string(d.join("real.txt")).unwrap(), "keep");
        write_atomic(Path::new("/dev/null"), b"discarded").unwrap();
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn fresh_dir_rules() {
        let d = scratch("fresh");
        prepare_fresh_dir(&d.join("new/deeper"), false).unwrap();
        prepare_fresh_dir(&d.join("new/deeper"), false).unwrap(); // empty: fine
        std::fs::write(d.join("new/deeper/mine.txt"), "user data").unwrap();
        assert!(prepare_fresh_dir(&d.join("new/deeper"), false).is_err());
        prepare_fresh_dir(&d.join("new/deeper"), true).unwrap();
        assert!(prepare_fresh_dir(&d.join("new/deeper/mine.txt"), true).is_err());
        let _ = std::fs::remove_dir_all(&d);
    }
}
