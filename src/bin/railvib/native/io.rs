//! The command line's input and output: standard output that ends quietly on a closed pipe
//! and with one line on a full disk, input files read with a size cap and refused when not
//! UTF-8, and output files written all or nothing (temporary names, renamed at the end).
//!
//! Exit codes: 0 success, also when the reader of standard output closed it (`| head`: the
//! reader had what it wanted, nothing is said); 1 an output or input that cannot be written
//! or read (the path and the system's reason are named); 2 an input that is refused (invalid
//! parameters, a file over its size cap or not UTF-8, a malformed CSV).

use super::failure::Failure;
use std::fs::{self, File};
use std::io::{self, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

/// Largest parameter file read (bytes): far above any parameter set (a few KB), room for a
/// measured profile given inside it.
pub const PARAMS_MAX_BYTES: u64 = 64 << 20;

/// Largest CSV read (bytes): a measured profile of millions of rows, a `channels.csv` of a
/// minute at 5 kHz.
pub const CSV_MAX_BYTES: u64 = 512 << 20;

/// Writes `text` and a newline to standard output. A closed pipe ends the program quietly
/// with exit 0 ([`Failure::quiet`]); any other failure (a full disk) is one line, exit 1.
pub fn print_stdout(text: &str) -> Result<(), Failure> {
    let out = io::stdout();
    let mut w = out.lock();
    let r = w
        .write_all(text.as_bytes())
        .and_then(|()| w.write_all(b"\n"))
        .and_then(|()| w.flush());
    r.map_err(|e| {
        if e.kind() == io::ErrorKind::BrokenPipe {
            Failure::quiet()
        } else {
            Failure {
                code: 1,
                message: format!("cannot write to standard output: {e}"),
            }
        }
    })
}

/// Reads a whole input file as UTF-8 text of at most `cap` bytes; `what` names it in the
/// messages ("parameter file", "CSV"). Refusals (too large, not UTF-8) exit 2, a file that
/// cannot be opened or read exits 1.
pub fn read_input(path: &Path, what: &str, cap: u64) -> Result<String, Failure> {
    let file = File::open(path).map_err(|e| Failure {
        code: 1,
        message: format!("cannot read {} {}: {e}", what, path.display()),
    })?;
    let mut bytes = Vec::new();
    if let Ok(m) = file.metadata() {
        if m.is_file() && m.len() <= cap {
            bytes.reserve_exact(m.len() as usize + 1);
        }
    }
    file.take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Failure {
            code: 1,
            message: format!("cannot read {} {}: {e}", what, path.display()),
        })?;
    if bytes.len() as u64 > cap {
        return Err(Failure {
            code: 2,
            message: format!(
                "{}: the {what} is larger than its size limit of {} MB ({} bytes); a {what} \
                 is text of at most that size",
                path.display(),
                cap >> 20,
                cap
            ),
        });
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let b = e.as_bytes();
        let line = b[..at].iter().filter(|&&c| c == b'\n').count() + 1;
        let column = at
            - b[..at]
                .iter()
                .rposition(|&c| c == b'\n')
                .map_or(0, |p| p + 1)
            + 1;
        Failure {
            code: 2,
            message: format!(
                "{}: the {what} is not UTF-8 text (byte 0x{:02X} at line {line}, column \
                 {column}); save it as UTF-8",
                path.display(),
                b[at]
            ),
        }
    })
}

/// The output files of one command in one directory, written all or nothing: checked
/// before any work ([`OutDir::prepare`]), each written to a temporary name beside its final
/// one, and renamed only when every one is written ([`OutDir::commit`]). Dropped without a
/// commit, it removes what it wrote and the directories it created.
pub struct OutDir {
    dir: PathBuf,
    /// Directories created by `prepare`, outermost first.
    created: Vec<PathBuf>,
    /// (temporary, final) paths written so far.
    written: Vec<(PathBuf, PathBuf)>,
    /// Final paths that are not regular files (a device): written in place, not renamed.
    direct: Vec<PathBuf>,
    committed: bool,
}

pub fn io_failure(what: &str, path: &Path, e: impl std::fmt::Display) -> Failure {
    Failure {
        code: 1,
        message: format!("cannot {what} {}: {e}", path.display()),
    }
}

impl OutDir {
    /// Checks that `dir` is (or can be made) a writable directory in which each of `names`
    /// can be written (none of them is a directory), creating the missing directories; a
    /// failure names the path and the reason, before any work.
    pub fn prepare(dir: &Path, names: &[&str]) -> Result<OutDir, Failure> {
        if dir.as_os_str().is_empty() {
            return Err(Failure {
                code: 2,
                message: "--out is empty: give a directory".into(),
            });
        }
        let mut out = OutDir {
            dir: dir.to_path_buf(),
            created: Vec::new(),
            written: Vec::new(),
            direct: Vec::new(),
            committed: false,
        };
        // The missing directories, innermost first, up to the first that exists.
        let mut missing = Vec::new();
        let mut p = dir;
        loop {
            match fs::metadata(p) {
                Ok(m) if m.is_dir() => break,
                Ok(_) => {
                    return Err(if p == dir {
                        io_failure("write into", dir, "it is a file, not a directory")
                    } else {
                        io_failure(
                            "create",
                            dir,
                            format!("{} is a file, not a directory", p.display()),
                        )
                    })
                }
                Err(_) => {
                    missing.push(p.to_path_buf());
                    match p.parent() {
                        Some(q) if !q.as_os_str().is_empty() => p = q,
                        _ => break,
                    }
                }
            }
        }
        for m in missing.into_iter().rev() {
            fs::create_dir(&m).map_err(|e| {
                if m == dir {
                    io_failure("create", dir, e)
                } else {
                    io_failure("create", dir, format!("{}: {e}", m.display()))
                }
            })?;
            out.created.push(m);
        }
        for name in names {
            let target = dir.join(name);
            if target.is_dir() {
                return Err(io_failure("write", &target, "it is a directory"));
            }
        }
        // A probe file: the directory takes new files (permissions, a read-only mount).
        let probe = dir.join(format!(".railvib-probe-{}", std::process::id()));
        File::create(&probe).map_err(|e| io_failure("write into", dir, e))?;
        let _ = fs::remove_file(&probe);
        Ok(out)
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Opens `name` for writing (at its temporary name, or in place for a device or a pipe),
    /// for a caller that fills it itself (on another thread while the run goes on); the
    /// file is kept or removed with the others.
    pub fn open(&mut self, name: &str) -> Result<File, Failure> {
        let target = self.dir.join(name);
        // A device (`/dev/null`, `/dev/full`) or a pipe is written in place.
        let special = fs::metadata(&target).is_ok_and(|m| !m.is_file() && !m.is_dir());
        let path = if special {
            target.clone()
        } else {
            self.dir.join(format!(".{name}.tmp-{}", std::process::id()))
        };
        let file = if special {
            fs::OpenOptions::new().write(true).open(&path)
        } else {
            File::create(&path)
        }
        .map_err(|e| io_failure("write", &target, e))?;
        if special {
            self.direct.push(target);
        } else {
            self.written.push((path, target));
        }
        Ok(file)
    }

    /// Writes `name` (to its temporary name) with `fill`.
    pub fn write(
        &mut self,
        name: &str,
        fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> Result<(), Failure> {
        let target = self.dir.join(name);
        let mut w = BufWriter::new(self.open(name)?);
        fill(&mut w)
            .and_then(|()| w.flush())
            .map_err(|e| io_failure("write", &target, e))
    }

    /// Writes `name` with the whole `text`.
    pub fn write_text(&mut self, name: &str, text: &str) -> Result<(), Failure> {
        self.write(name, |w| w.write_all(text.as_bytes()))
    }

    /// Renames every file written to its final name; returns the final paths.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, Failure> {
        let mut done = Vec::new();
        for (tmp, target) in std::mem::take(&mut self.written) {
            if let Err(e) = fs::rename(&tmp, &target) {
                let _ = fs::remove_file(&tmp);
                return Err(io_failure("write", &target, e));
            }
            done.push(target);
        }
        done.append(&mut self.direct);
        self.committed = true;
        Ok(done)
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        for (tmp, _) in &self.written {
            let _ = fs::remove_file(tmp);
        }
        if !self.committed {
            for d in self.created.iter().rev() {
                let _ = fs::remove_dir(d);
            }
        }
    }
}

/// One output file (`irregularity --out FILE.csv`), all or nothing as [`OutDir`].
pub struct OutFile {
    dir: OutDir,
    name: String,
    path: PathBuf,
}

impl OutFile {
    /// Checks before any work that `path` can be written: its directory exists or can be
    /// made and takes files, and `path` is not a directory.
    pub fn prepare(path: &Path) -> Result<OutFile, Failure> {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .filter(|_| !path.as_os_str().is_empty())
            .ok_or_else(|| Failure {
                code: 2,
                message: format!("--out {}: not a file name", path.display()),
            })?;
        if path.is_dir() {
            return Err(io_failure("write", path, "it is a directory"));
        }
        let parent = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let dir = OutDir::prepare(parent, &[]).map_err(|f| Failure {
            code: f.code,
            message: format!("cannot write {}: {}", path.display(), f.message),
        })?;
        Ok(OutFile {
            dir,
            name,
            path: path.to_path_buf(),
        })
    }

    /// Writes the file (to its temporary name) and renames it; returns its path.
    pub fn write_text(mut self, text: &str) -> Result<PathBuf, Failure> {
        self.dir.write_text(&self.name, text)?;
        self.dir.commit()?;
        Ok(self.path)
    }
}
