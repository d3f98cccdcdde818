//! Atomic file output: write beside the target, rename into place only on success.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, PoisonError, mpsc};
use std::thread::JoinHandle;

use super::IoError;

/// The temporary files of the [`AtomicFile`]s of this process not yet committed or
/// dropped (see [`remove_temporary_files`]).
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn live() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Deletes the temporary file of every [`AtomicFile`] of this process that is
/// neither committed nor dropped, and returns how many it deleted. For a handler of
/// SIGINT or SIGTERM that is about to end the process: the process then leaves no
/// partial output behind (the targets keep their old contents, or stay absent), as
/// a failed run does. The files' writers may keep writing to the unlinked files
/// until the process ends; a commit after this fails.
pub fn remove_temporary_files() -> usize {
    let mut files = live();
    let mut removed = 0;
    for path in files.drain(..) {
        if std::fs::remove_file(&path).is_ok() {
            removed += 1;
        }
    }
    removed
}

/// Bytes written between two background writebacks, bytes (64 MiB).
const SYNC_EVERY: u64 = 64 << 20;

/// A file being written atomically.
///
/// The bytes go to a temporary file in the target's directory (same file system,
/// so the final `rename` is atomic on POSIX). [`AtomicFile::commit`] flushes, syncs
/// and renames it over the target; dropping an uncommitted `AtomicFile` (an error, a
/// panic, an early return) deletes the temporary file, so a failed or interrupted
/// write never leaves a truncated file and never replaces a good one.
///
/// Large files are written back to the disk while they are written: every
/// 64 MiB a helper thread syncs the data written so far, so that the sync of
/// [`AtomicFile::commit`] finds little left to do.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    /// The file the rename replaces: `target` with its links followed.
    real: PathBuf,
    temp: PathBuf,
    writer: Option<BufWriter<File>>,
    /// The background writeback thread, started by the first 64 MiB.
    flusher: Option<Flusher>,
    /// Bytes written since the last writeback was asked for.
    unsynced: u64,
    /// Bytes between writebacks ([`SYNC_EVERY`]; smaller in tests).
    sync_every: u64,
}

/// A thread that syncs the temporary file's data each time it is asked to
/// (requests made while it is busy merge into one).
#[derive(Debug)]
struct Flusher {
    kick: mpsc::SyncSender<()>,
    thread: JoinHandle<std::io::Result<()>>,
}

impl Flusher {
    fn start(file: File) -> std::io::Result<Flusher> {
        let (kick, requests) = mpsc::sync_channel::<()>(1);
        let thread = std::thread::Builder::new()
            .name("scara3d-writeback".into())
            .spawn(move || {
                for () in requests {
                    file.sync_data()?;
                }
                Ok(())
            })?;
        Ok(Flusher { kick, thread })
    }

    /// Asks for a writeback of everything written so far (no wait).
    fn kick(&self) {
        // Full: a writeback is pending and will cover these bytes too. Gone: the
        // thread stopped on an error, which `stop` reports.
        let _ = self.kick.try_send(());
    }

    /// Stops the thread and returns its first error.
    fn stop(self) -> std::io::Result<()> {
        drop(self.kick);
        self.thread
            .join()
            .unwrap_or_else(|_| Err(std::io::Error::other("the writeback thread panicked")))
    }
}

/// Where a write to a path lands: the file it names once its symbolic links are
/// followed, and the permissions of the file already there (see [`destination`]).
#[derive(Debug)]
pub(crate) struct Destination {
    /// The file the rename replaces (the path itself when it is no link).
    pub(crate) real: PathBuf,
    /// The directory of `real`, where the temporary file goes.
    pub(crate) dir: PathBuf,
    /// The permissions of the file at `real`, which the new file takes; `None` when
    /// there is none yet.
    pub(crate) permissions: Option<std::fs::Permissions>,
    /// Whether a link was followed (`real` differs from the path given).
    pub(crate) followed: bool,
}

impl Destination {
    /// An I/O error at the destination, saying which file a link led to (found by
    /// review: a link into a missing folder said only "No such file or directory").
    pub(crate) fn explain(&self, e: std::io::Error) -> std::io::Error {
        if self.followed {
            std::io::Error::new(
                e.kind(),
                format!("{e} (the link leads to {})", self.real.display()),
            )
        } else {
            e
        }
    }
}

/// `target` with its symbolic links followed (absolute, or relative to the link's
/// folder), and the metadata of what is there (`None`: nothing yet, a new file or a
/// link to one). Errors: a link that cannot be read, a chain of more than 40.
fn follow_links(target: &Path) -> Result<(PathBuf, Option<std::fs::Metadata>), String> {
    let mut real = target.to_path_buf();
    for _ in 0..=MAX_LINKS {
        match std::fs::symlink_metadata(&real) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = std::fs::read_link(&real)
                    .map_err(|e| format!("is a symbolic link that cannot be read ({e})"))?;
                real = match real.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            Ok(meta) => return Ok((real, Some(meta))),
            Err(_) => return Ok((real, None)),
        }
    }
    Err(format!(
        "is a chain of more than {MAX_LINKS} symbolic links (a loop?)"
    ))
}

/// True when writing `a` and writing `b` would land on the same file: each path
/// with its symbolic links followed and its folder resolved, whether the file
/// exists yet or not (found by review: `--plot p.png`, a link to the job file or
/// to the trajectory's `-o` file, overwrote it). Paths that cannot be resolved
/// compare as [`same_file`] does.
#[must_use]
pub fn same_destination(a: &Path, b: &Path) -> bool {
    let land = |p: &Path| -> Option<PathBuf> {
        let (real, _) = follow_links(p).ok()?;
        let name = real.file_name()?;
        let dir = match real.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        Some(dir.canonicalize().ok()?.join(name))
    };
    match (land(a), land(b)) {
        (Some(x), Some(y)) => x == y,
        _ => same_file(a, b),
    }
}

/// Most symbolic links followed from one path (Linux's limit).
const MAX_LINKS: usize = 40;

/// Where writing `target` through a temporary file and a rename must land, and
/// what it may replace: a symbolic link is followed (the link stays a link and the
/// file it names gets the new contents, where a rename over the link replaced the
/// link itself), an existing file keeps its permissions (the temporary file gets
/// them before the rename; not its owner or group, which become the writer's, nor
/// its hard links, which keep the old contents), and an existing file this process
/// may not write is refused, where a rename, which needs only the directory's
/// permission, replaced it (found by review: `plan -o` over a read-only file, and
/// over a link, succeeded and did both). Only a regular file is ever replaced: a
/// device, FIFO or socket, named or linked to, is refused (a link to `/dev/null`
/// would otherwise have replaced the device with a file).
///
/// Errors (the reason, for the caller's error with the path as given): a
/// directory, a special file, a file without write permission, a link that cannot
/// be read or a chain of more than 40.
pub(crate) fn destination(target: &Path) -> Result<Destination, String> {
    let (real, existing) = follow_links(target)?;
    let through = |what: &str| {
        if real == target {
            format!("is {what}")
        } else {
            format!("is a link to {what} ({})", real.display())
        }
    };
    if let Some(meta) = &existing {
        if meta.is_dir() {
            return Err(through("a directory, not a file"));
        }
        if !meta.is_file() {
            return Err(through(
                "a special file (a device, FIFO or socket), not a regular file: only a regular file is written",
            ));
        }
    }
    // Whether this process may write the file, as the system decides it (its
    // owner, its mode, root): opened for writing, neither created nor truncated,
    // and closed again. Regular files only (opening a FIFO would wait for a reader).
    if existing.as_ref().is_some_and(std::fs::Metadata::is_file)
        && let Err(e) = std::fs::OpenOptions::new().write(true).open(&real)
        && e.kind() == std::io::ErrorKind::PermissionDenied
    {
        return Err(
            "is a file this process may not write (read-only?): it is left as it was; make it writable, or write elsewhere".into(),
        );
    }
    let dir = match real.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok(Destination {
        followed: real != target,
        real,
        dir,
        permissions: existing
            .filter(std::fs::Metadata::is_file)
            .map(|m| m.permissions()),
    })
}

impl AtomicFile {
    /// Starts writing `target`. Fails if the directory does not exist or is not
    /// writable, if `target` is an existing directory or special file (a device,
    /// FIFO or socket), or an existing file this process may not write. A symbolic link is followed: the file it names gets the
    /// contents, and the link stays. An existing file keeps its permissions.
    pub fn create(target: &Path) -> Result<AtomicFile, IoError> {
        let invalid = |reason: String| IoError::Invalid {
            path: target.to_path_buf(),
            reason,
        };
        let dest = destination(target).map_err(invalid)?;
        let name = dest
            .real
            .file_name()
            .ok_or_else(|| invalid("has no file name".into()))?;
        let temp = dest
            .dir
            .join(temp_name(name, &format!(".{}.tmp", std::process::id())));
        // Registered before it exists, so that a signal handler running at any
        // moment after the creation finds it.
        live().push(temp.clone());
        let io = |e| IoError::Io {
            path: target.to_path_buf(),
            source: dest.explain(e),
        };
        let file = File::create(&temp)
            .and_then(|file| {
                // The target's mode on the new file (writing goes on through the
                // open handle whatever the mode).
                if let Some(p) = dest.permissions.clone() {
                    file.set_permissions(p)?;
                }
                Ok(file)
            })
            .map_err(|e| {
                let _ = std::fs::remove_file(&temp);
                forget(&temp);
                io(e)
            })?;
        Ok(AtomicFile {
            target: target.to_path_buf(),
            real: dest.real,
            temp,
            writer: Some(BufWriter::with_capacity(1 << 16, file)),
            flusher: None,
            unsynced: 0,
            sync_every: SYNC_EVERY,
        })
    }

    /// The buffered writer of the temporary file.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer
            .as_mut()
            .expect("AtomicFile writer is present until commit")
    }

    /// The final path.
    #[must_use]
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Counts `n` bytes accepted and asks for a background writeback every
    /// `sync_every` bytes.
    fn written(&mut self, n: usize) -> std::io::Result<()> {
        self.unsynced += n as u64;
        if self.unsynced < self.sync_every {
            return Ok(());
        }
        self.unsynced = 0;
        if self.flusher.is_none() {
            let file = self.writer().get_ref().try_clone()?;
            self.flusher = Some(Flusher::start(file)?);
        }
        if let Some(f) = &self.flusher {
            f.kick();
        }
        Ok(())
    }

    /// Flushes and syncs the data and renames the temporary file over the target.
    pub fn commit(mut self) -> Result<(), IoError> {
        let io = |e| IoError::Io {
            path: self.target.clone(),
            source: e,
        };
        let writer = self.writer.take().expect("commit is called once");
        let file = writer.into_inner().map_err(|e| io(e.into_error()));
        // Even when the flush failed: the thread must stop before the file is
        // removed (by the error path, `Drop`).
        let background = self
            .flusher
            .take()
            .map_or(Ok(()), Flusher::stop)
            .map_err(io);
        let file = match (file, background) {
            (Ok(f), Ok(())) => f,
            (Err(e), _) | (Ok(_), Err(e)) => {
                // Not renamed: remove the temporary file, as `Drop` would.
                let _ = std::fs::remove_file(&self.temp);
                return Err(e);
            }
        };
        if let Err(e) = file.sync_all() {
            let _ = std::fs::remove_file(&self.temp);
            return Err(io(e));
        }
        drop(file);
        if let Err(e) = std::fs::rename(&self.temp, &self.real) {
            let _ = std::fs::remove_file(&self.temp);
            return Err(io(e));
        }
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.writer().write(buf)?;
        self.written(n)?;
        Ok(n)
    }
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.writer().write_all(buf)?;
        self.written(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.writer().flush()
    }
}

/// Most bytes of a file name on the common file systems (ext4, XFS, APFS, NTFS in
/// UTF-16 units).
const NAME_MAX: usize = 255;

/// The name of the temporary file beside a target named `name`: `.` + `name` +
/// `suffix`, with `name` shortened (at a character boundary) when the whole would be
/// longer than [`NAME_MAX`] bytes, so that a target whose own name is valid gets a
/// valid temporary name (found by review: a 250-character name failed with "File
/// name too long" because of the suffix).
pub(crate) fn temp_name(name: &std::ffi::OsStr, suffix: &str) -> std::ffi::OsString {
    let mut out = std::ffi::OsString::from(".");
    if 1 + name.len() + suffix.len() <= NAME_MAX {
        out.push(name);
    } else {
        let text = name.to_string_lossy();
        let room = NAME_MAX.saturating_sub(1 + suffix.len());
        let cut = (0..=room.min(text.len()))
            .rev()
            .find(|&i| text.is_char_boundary(i))
            .unwrap_or(0);
        out.push(&text[..cut]);
    }
    out.push(suffix);
    out
}

/// Puts `temp` on the list of live temporary files that [`remove_temporary_files`]
/// deletes: for the other writers of this crate that write beside a target and
/// rename (the plot), so that a signal leaves none of their files behind either.
/// Call it before creating the file, and [`forget`] after renaming or removing it.
pub(crate) fn track(temp: PathBuf) {
    live().push(temp);
}

/// Takes `temp` off the list of live temporary files.
pub(crate) fn forget(temp: &Path) {
    let mut files = live();
    if let Some(i) = files.iter().position(|p| p == temp) {
        files.swap_remove(i);
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if let Some(f) = self.flusher.take() {
            let _ = f.stop();
        }
        if self.writer.take().is_some() {
            // Not committed: discard the partial output. Nothing useful can be done
            // if removal fails, and the target was never touched.
            let _ = std::fs::remove_file(&self.temp);
        }
        // Committed (renamed) or removed: nothing left for a signal handler.
        forget(&self.temp);
    }
}

/// True when `a` and `b` name the same existing file (after resolving links and
/// relative paths). Used to refuse writing a trajectory over its own job file.
#[must_use]
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("scara3d-atomic-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// A target whose name is as long as a name may be (255 bytes) is written: its
    /// temporary name is shortened (found by review: "File name too long" for a
    /// valid 250-character name), at a character boundary; short names are kept.
    #[test]
    fn a_name_of_the_longest_length_gets_a_valid_temporary_name() {
        let d = tmpdir("long");
        for name in [
            format!("{}.csv", "a".repeat(251)),
            format!("{}.csv", "é".repeat(125)),
        ] {
            assert!(name.len() <= NAME_MAX, "{}", name.len());
            let target = d.join(&name);
            let temp = temp_name(target.file_name().unwrap(), ".12345.tmp");
            let temp = temp.to_str().unwrap();
            assert!(
                temp.len() <= NAME_MAX && (temp.starts_with(".a") || temp.starts_with(".é")),
                "{temp}"
            );
            assert!(temp.ends_with(".12345.tmp"), "{temp}");
            let mut f = AtomicFile::create(&target).unwrap();
            f.write_all(b"x").unwrap();
            f.commit().unwrap();
            assert_eq!(std::fs::read_to_string(&target).unwrap(), "x");
            assert_eq!(entries(&d), vec![name.clone()]);
            std::fs::remove_file(&target).unwrap();
        }
        assert_eq!(
            temp_name(std::ffi::OsStr::new("out.csv"), ".7.tmp"),
            std::ffi::OsString::from(".out.csv.7.tmp")
        );
    }

    #[test]
    fn commit_replaces_target_and_leaves_no_temp() {
        let d = tmpdir("commit");
        let target = d.join("out.csv");
        std::fs::write(&target, "old").unwrap();
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"new contents").unwrap();
        // Before commit, the old file is intact.
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "old");
        f.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new contents");
        assert_eq!(entries(&d), vec!["out.csv".to_string()]);
    }

    #[test]
    fn dropped_without_commit_keeps_old_file_and_removes_temp() {
        let d = tmpdir("drop");
        let target = d.join("out.csv");
        std::fs::write(&target, "good").unwrap();
        {
            let mut f = AtomicFile::create(&target).unwrap();
            f.write_all(b"half a fi").unwrap();
        }
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "good");
        assert_eq!(entries(&d), vec!["out.csv".to_string()]);
        // And no file appears where none was.
        let fresh = d.join("fresh.csv");
        drop(AtomicFile::create(&fresh).unwrap());
        assert!(!fresh.exists());
    }

    /// Many background writebacks while writing (one every 1000 bytes here): the
    /// content is exactly what was written, in order, and no temporary file or
    /// thread is left, whether committed or dropped.
    #[test]
    fn background_writeback_keeps_content_and_contract() {
        let d = tmpdir("flush");
        let target = d.join("big.csv");
        std::fs::write(&target, "previous").unwrap();
        let expected: Vec<u8> = (0..200_000u32).map(|i| (i * 7 % 251) as u8).collect();
        let mut f = AtomicFile::create(&target).unwrap();
        f.sync_every = 1000;
        for piece in expected.chunks(777) {
            f.write_all(piece).unwrap();
        }
        let n = f.write(&expected[..10]).unwrap();
        assert!(
            f.flusher.is_some(),
            "the writeback thread should have started"
        );
        assert_eq!(std::fs::read(&target).unwrap(), b"previous");
        f.commit().unwrap();
        let mut want = expected.clone();
        want.extend_from_slice(&expected[..n]);
        assert_eq!(std::fs::read(&target).unwrap(), want);
        assert_eq!(entries(&d), vec!["big.csv".to_string()]);
        // Dropped after writebacks: the old file stays, the temporary goes.
        let mut f = AtomicFile::create(&target).unwrap();
        f.sync_every = 1000;
        f.write_all(&expected).unwrap();
        assert!(f.flusher.is_some());
        drop(f);
        assert_eq!(std::fs::read(&target).unwrap(), want);
        assert_eq!(entries(&d), vec!["big.csv".to_string()]);
    }

    /// A commit that cannot rename (the target became a directory meanwhile) fails,
    /// names the path, and leaves no temporary file.
    #[test]
    fn failed_commit_leaves_no_temp() {
        let d = tmpdir("failcommit");
        let target = d.join("out.csv");
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"data").unwrap();
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("keep"), "x").unwrap();
        let e = f.commit().unwrap_err();
        assert!(e.to_string().contains("out.csv"), "{e}");
        assert_eq!(entries(&d), vec!["out.csv".to_string()]);
        assert!(target.join("keep").exists());
    }

    #[test]
    fn errors_name_the_path() {
        let d = tmpdir("err");
        let e = AtomicFile::create(&d.join("no/such/dir/out.csv")).unwrap_err();
        assert!(e.to_string().contains("no/such/dir/out.csv"), "{e}");
        let e = AtomicFile::create(&d).unwrap_err();
        assert!(e.to_string().contains("directory"), "{e}");
    }

    /// A symbolic link is followed, not replaced: the file it names (absolute or
    /// relative, in another directory, or not there yet) gets the contents and the
    /// link stays a link; a link to a directory and a loop of links are refused and
    /// change nothing (found by review: the rename replaced the link with a file).
    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_is_written_through() {
        use std::os::unix::fs::symlink;
        let d = tmpdir("link");
        let real_dir = d.join("real");
        std::fs::create_dir(&real_dir).unwrap();
        let real = real_dir.join("target.csv");
        std::fs::write(&real, "old").unwrap();
        let write = |path: &Path, text: &str| -> Result<(), IoError> {
            let mut f = AtomicFile::create(path)?;
            f.write_all(text.as_bytes()).unwrap();
            f.commit()
        };
        // Absolute, then relative (to the link's own directory), then a chain.
        symlink(&real, d.join("abs.csv")).unwrap();
        symlink("real/target.csv", d.join("rel.csv")).unwrap();
        symlink("rel.csv", d.join("chain.csv")).unwrap();
        for (link, text) in [
            ("abs.csv", "one"),
            ("rel.csv", "two"),
            ("chain.csv", "three"),
        ] {
            write(&d.join(link), text).unwrap();
            assert!(
                std::fs::symlink_metadata(d.join(link))
                    .unwrap()
                    .file_type()
                    .is_symlink(),
                "{link} is still a link"
            );
            assert_eq!(std::fs::read_to_string(&real).unwrap(), text, "{link}");
        }
        assert_eq!(entries(&real_dir), vec!["target.csv".to_string()]);
        // A link to a file not there yet: the file is made, the link stays.
        symlink("real/new.csv", d.join("dangling.csv")).unwrap();
        write(&d.join("dangling.csv"), "new").unwrap();
        assert_eq!(
            std::fs::read_to_string(real_dir.join("new.csv")).unwrap(),
            "new"
        );
        assert!(
            std::fs::symlink_metadata(d.join("dangling.csv"))
                .unwrap()
                .file_type()
                .is_symlink()
        );
        // A link to a directory, and a loop.
        symlink(&real_dir, d.join("dir.csv")).unwrap();
        let e = write(&d.join("dir.csv"), "x").unwrap_err().to_string();
        assert!(
            e.contains("dir.csv") && e.contains("link to a directory"),
            "{e}"
        );
        symlink("loop_b.csv", d.join("loop_a.csv")).unwrap();
        symlink("loop_a.csv", d.join("loop_b.csv")).unwrap();
        let e = write(&d.join("loop_a.csv"), "x").unwrap_err().to_string();
        assert!(
            e.contains("loop_a.csv") && e.contains("symbolic links"),
            "{e}"
        );
        let mut names = entries(&d);
        names.retain(|n| n.starts_with('.'));
        assert!(names.is_empty(), "temporary files left: {names:?}");
    }

    /// A device, FIFO or socket is never replaced, named or linked to (found by
    /// review: a link to `/dev/null` would have replaced the device with a file),
    /// and a link into a missing folder names where it leads.
    #[cfg(unix)]
    #[test]
    fn special_files_are_refused_and_links_say_where_they_lead() {
        use std::os::unix::fs::{FileTypeExt, symlink};
        let d = tmpdir("special");
        let null = Path::new("/dev/null");
        symlink(null, d.join("null.csv")).unwrap();
        for path in [null.to_path_buf(), d.join("null.csv")] {
            let e = AtomicFile::create(&path).unwrap_err().to_string();
            assert!(e.contains("special file"), "{e}");
        }
        assert!(
            std::fs::metadata(null)
                .unwrap()
                .file_type()
                .is_char_device()
        );
        symlink("missing/dir/out.csv", d.join("lost.csv")).unwrap();
        let e = AtomicFile::create(&d.join("lost.csv"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("lost.csv") && e.contains("the link leads to"),
            "{e}"
        );
        assert!(e.contains("missing/dir/out.csv"), "{e}");
    }

    /// `same_destination`: a link and the file it names, whether that exists yet
    /// or not, and the same file by two spellings, land on one file; others do not.
    #[cfg(unix)]
    #[test]
    fn same_destination_follows_links_to_files_not_there_yet() {
        use std::os::unix::fs::symlink;
        let d = tmpdir("samedest");
        std::fs::write(d.join("job.toml"), "x").unwrap();
        symlink("job.toml", d.join("p.png")).unwrap();
        symlink("o.csv", d.join("q.png")).unwrap();
        assert!(same_destination(&d.join("p.png"), &d.join("job.toml")));
        assert!(same_destination(&d.join("q.png"), &d.join("o.csv")));
        assert!(same_destination(
            &d.join("o.csv"),
            &d.join(".").join("o.csv")
        ));
        assert!(!same_destination(&d.join("q.png"), &d.join("job.toml")));
        assert!(!same_destination(&d.join("a.csv"), &d.join("b.csv")));
    }

    /// An existing file keeps its mode; one this process may not write is refused
    /// and left as it was (found by review: a read-only file was replaced, mode 644).
    /// Whether a mode-444 file may be written is the system's decision (root may):
    /// either way the outcome is checked.
    #[cfg(unix)]
    #[test]
    fn an_existing_file_keeps_its_mode_and_a_read_only_one_is_refused() {
        use std::os::unix::fs::PermissionsExt;
        let d = tmpdir("mode");
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        let target = d.join("out.csv");
        std::fs::write(&target, "old").unwrap();
        std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o640)).unwrap();
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"new").unwrap();
        f.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        assert_eq!(mode(&target), 0o640);
        // A new file gets the process's default mode (not the one above).
        let fresh = d.join("fresh.csv");
        AtomicFile::create(&fresh).unwrap().commit().unwrap();
        assert!(fresh.exists());
        // Read-only.
        std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o444)).unwrap();
        let writable = std::fs::OpenOptions::new()
            .write(true)
            .open(&target)
            .is_ok();
        match AtomicFile::create(&target) {
            Ok(mut f) => {
                assert!(writable, "a file this process may not write was accepted");
                f.write_all(b"root").unwrap();
                f.commit().unwrap();
                assert_eq!(std::fs::read_to_string(&target).unwrap(), "root");
                assert_eq!(mode(&target), 0o444);
            }
            Err(e) => {
                assert!(!writable, "a writable file was refused: {e}");
                let e = e.to_string();
                assert!(e.contains("out.csv") && e.contains("may not write"), "{e}");
                assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
            }
        }
        let mut names = entries(&d);
        names.retain(|n| n.starts_with('.'));
        assert!(names.is_empty(), "temporary files left: {names:?}");
    }

    #[test]
    fn same_file_resolves_relative_paths() {
        let d = tmpdir("same");
        let a = d.join("job.toml");
        std::fs::write(&a, "x").unwrap();
        let b = d.join(".").join("job.toml");
        assert!(same_file(&a, &b));
        assert!(!same_file(&a, &d.join("other.toml")));
    }
}
