//! Atomic file output: write beside the target, rename into place only on success.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::IoError;

/// A file being written atomically.
///
/// The bytes go to a temporary file in the target's directory (same file system,
/// so the final `rename` is atomic on POSIX). [`AtomicFile::commit`] flushes, syncs
/// and renames it over the target; dropping an uncommitted `AtomicFile` (an error, a
/// panic, an early return) deletes the temporary file, so a failed or interrupted
/// write never leaves a truncated file and never replaces a good one.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Starts writing `target`. Fails if the directory does not exist or is not
    /// writable, or if `target` is an existing directory.
    pub fn create(target: &Path) -> Result<AtomicFile, IoError> {
        if target.is_dir() {
            return Err(IoError::Invalid {
                path: target.to_path_buf(),
                reason: "is a directory, not a file".into(),
            });
        }
        let name = target.file_name().ok_or_else(|| IoError::Invalid {
            path: target.to_path_buf(),
            reason: "has no file name".into(),
        })?;
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(name);
        temp_name.push(format!(".{}.tmp", std::process::id()));
        let temp = dir.join(temp_name);
        let file = File::create(&temp).map_err(|e| IoError::Io {
            path: target.to_path_buf(),
            source: e,
        })?;
        Ok(AtomicFile {
            target: target.to_path_buf(),
            temp,
            writer: Some(BufWriter::with_capacity(1 << 16, file)),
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

    /// Flushes and syncs the data and renames the temporary file over the target.
    pub fn commit(mut self) -> Result<(), IoError> {
        let io = |e| IoError::Io {
            path: self.target.clone(),
            source: e,
        };
        let writer = self.writer.take().expect("commit is called once");
        let file = writer.into_inner().map_err(|e| io(e.into_error()))?;
        file.sync_all().map_err(io)?;
        drop(file);
        std::fs::rename(&self.temp, &self.target).map_err(io)?;
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer().write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.writer().write_all(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.writer().flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            // Not committed: discard the partial output. Nothing useful can be done
            // if removal fails, and the target was never touched.
            let _ = std::fs::remove_file(&self.temp);
        }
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

    #[test]
    fn errors_name_the_path() {
        let d = tmpdir("err");
        let e = AtomicFile::create(&d.join("no/such/dir/out.csv")).unwrap_err();
        assert!(e.to_string().contains("no/such/dir/out.csv"), "{e}");
        let e = AtomicFile::create(&d).unwrap_err();
        assert!(e.to_string().contains("directory"), "{e}");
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
