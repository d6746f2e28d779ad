//! A run's outputs replaced as a whole: every file is written into a staging folder beside
//! the output folder, on the same filesystem, and the finished set is swapped in at the end.
//!
//! - On Linux the swap is one `renameat2(RENAME_EXCHANGE)`: the output folder shows either the
//!   whole previous set or the whole new one, at every instant. The previous set, now in the
//!   staging folder's place, is then deleted. Where the exchange is not available (other
//!   systems, filesystems without it) the old folder is renamed aside and the new one renamed
//!   in: between those two renames, a window of two system calls, the output folder does not
//!   exist (the old set is whole beside it, under the staging name).
//! - The user's own files in the output folder (every name a draw run does not write, see
//!   [`super::names::ALL`], or those `scriber sweep` writes) are carried into the staging folder as hard links (folders are
//!   recreated with their owner and permissions, not their timestamps; their files linked)
//!   just before the swap, so they are in the output folder before and after it. A file that
//!   cannot be linked (on another filesystem mounted inside the output folder, say) fails
//!   the run with the previous set in place. Files a previous run wrote and this one does not (plots under
//!   `--no-plots`, the CSV under `--no-csv`) go with the previous set.
//! - A run that fails (bad input, a full disk, an unwritable file) or is interrupted
//!   (SIGINT, SIGTERM) removes its staging folder and leaves the previous set as it was. A run
//!   killed outright (SIGKILL, a crash) leaves its staging folder, named with its process id
//!   (`.NAME.scriber-PID-XXXX`); the next run into that folder removes it once that process is
//!   gone, and says so.
//! - The output folder must be a folder of its own: an existing file, the current folder or
//!   one containing it (`--out .`), the filesystem root and a mount point are refused, because
//!   a folder cannot be swapped there (or the shell would be left in a deleted folder). A
//!   symbolic link to a folder is followed: the folder it points to is replaced and the link
//!   stays.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, Once};

/// The staging folder of this process and the output folder it will replace, for the signal
/// handler (which removes the staging folder) and for messages (which name the output
/// folder's file, not the staging folder's). Held during the swap, so an interrupt waits for
/// the swap to finish.
static ACTIVE: Mutex<Option<(PathBuf, PathBuf)>> = Mutex::new(None);

fn active() -> MutexGuard<'static, Option<(PathBuf, PathBuf)>> {
    ACTIVE.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// `path` as the user will know it: a path in the staging folder is shown in the output
/// folder it is written for.
pub fn shown(path: &Path) -> PathBuf {
    if let Some((staging, target)) = active().as_ref() {
        if let Ok(rest) = path.strip_prefix(staging) {
            return target.join(rest);
        }
    }
    path.to_path_buf()
}

/// The output folder of a run being written, staged beside it until [`OutputSet::commit`];
/// dropped uncommitted, the staging folder is removed and the output folder stays as it was.
pub struct OutputSet {
    /// The output folder as the user named it (for messages).
    named: PathBuf,
    /// The output folder, absolute and with symbolic links resolved.
    target: PathBuf,
    staging: PathBuf,
    /// The names this command writes; anything else in the output folder is the user's.
    outputs: &'static [&'static str],
    done: bool,
}

impl OutputSet {
    /// Checks that `out` can be replaced as a whole, removes staging folders that killed runs
    /// left beside it (saying so on stderr unless `quiet`), and creates this run's: the
    /// outputs of a draw run ([`super::names::ALL`]).
    pub fn begin(out: &Path, quiet: bool) -> Result<Self> {
        Self::begin_for(out, quiet, &super::names::ALL)
    }

    /// [`OutputSet::begin`] for a command that writes the files named `outputs` (everything
    /// else in the folder is carried over as the user's).
    pub fn begin_for(out: &Path, quiet: bool, outputs: &'static [&'static str]) -> Result<Self> {
        let target = resolve(out)?;
        let parent = target.parent().expect("resolve gives a path with a parent");
        let name = target.file_name().expect("resolve gives a path with a name");
        let prefix = format!(".{}.scriber-", name.to_string_lossy());
        let removed = remove_leftovers(parent, &prefix);
        if !removed.is_empty() && !quiet {
            eprintln!(
                "note: removed {} leftover staging folder(s) of killed runs beside {}",
                removed.len(),
                out.display()
            );
        }
        install_signal_handler()?;
        let staging = create_staging(parent, &prefix).with_context(|| {
            format!(
                "cannot create a staging folder in {} for --out {}",
                parent.display(),
                out.display()
            )
        })?;
        if let Ok(meta) = std::fs::metadata(&target) {
            // The new folder keeps the old one's permissions.
            let _ = std::fs::set_permissions(&staging, meta.permissions());
        }
        *active() = Some((staging.clone(), target.clone()));
        Ok(OutputSet {
            named: out.to_path_buf(),
            target,
            staging,
            outputs,
            done: false,
        })
    }

    /// The folder to write this run's files into.
    pub fn dir(&self) -> &Path {
        &self.staging
    }

    /// Carries the user's files over and swaps the staged set in; the previous set is
    /// deleted.
    pub fn commit(mut self) -> Result<()> {
        let mut guard = active();
        let shown = self.named.display().to_string();
        if self.target.is_dir() {
            carry_user_files(&self.target, &self.staging, self.outputs)
                .with_context(|| format!("cannot carry your own files in {shown} over to the new outputs"))?;
            let old = swap(&self.staging, &self.target, &shown, cfg!(target_os = "linux"))?;
            self.done = true;
            if let Err(e) = std::fs::remove_dir_all(&old) {
                eprintln!(
                    "warning: the new outputs are in {shown}, but the previous ones could not be removed from {}: {e}",
                    old.display()
                );
            }
        } else {
            std::fs::rename(&self.staging, &self.target)
                .with_context(|| format!("cannot move the new outputs into {shown}"))?;
            self.done = true;
        }
        *guard = None;
        Ok(())
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if !self.done {
            let mut guard = active();
            let _ = std::fs::remove_dir_all(&self.staging);
            *guard = None;
        }
    }
}

/// Puts the folder `staging` in the place of the folder `target`; returns where the previous
/// `target` now is (to be deleted). With `try_exchange`, one atomic exchange, else (or where
/// it is unsupported) `target` is renamed aside and `staging` renamed in; if the second
/// rename fails the first is undone.
fn swap(staging: &Path, target: &Path, shown: &str, try_exchange: bool) -> Result<PathBuf> {
    if try_exchange {
        match exchange(staging, target) {
            Ok(()) => return Ok(staging.to_path_buf()),
            Err(e) if exchange_unsupported(&e) => {}
            Err(e) => return Err(e).with_context(|| format!("cannot swap the new outputs into {shown}")),
        }
    }
    let aside = PathBuf::from(format!("{}-old", staging.display()));
    std::fs::rename(target, &aside)
        .with_context(|| format!("cannot move the previous outputs in {shown} aside"))?;
    if let Err(e) = std::fs::rename(staging, target) {
        let _ = std::fs::rename(&aside, target);
        return Err(e).with_context(|| format!("cannot move the new outputs into {shown}"));
    }
    Ok(aside)
}

/// The output folder, absolute with links resolved, after the checks that it can be swapped.
/// A missing folder's parents are created.
fn resolve(out: &Path) -> Result<PathBuf> {
    let shown = out.display();
    let target = match std::fs::metadata(out) {
        Ok(meta) if meta.is_dir() => {
            std::fs::canonicalize(out).with_context(|| format!("--out {shown}: cannot resolve the folder"))?
        }
        Ok(_) => bail!("--out {shown}: exists and is not a folder; give a folder for the outputs"),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(out).is_ok() {
                bail!("--out {shown}: is a symbolic link to nothing; give a folder for the outputs");
            }
            let name = match out.file_name() {
                Some(name) => name.to_os_string(),
                None => bail!("--out {shown}: expected a folder name"),
            };
            let parent = match out.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            std::fs::create_dir_all(parent).with_context(|| format!("cannot create {}", parent.display()))?;
            std::fs::canonicalize(parent)
                .with_context(|| format!("--out {shown}: cannot resolve {}", parent.display()))?
                .join(name)
        }
        Err(e) => return Err(e).with_context(|| format!("--out {shown}: cannot read")),
    };
    let Some(parent) = target.parent() else {
        bail!("--out {shown}: is the filesystem root; scriber replaces its output folder as a whole, give a folder of its own");
    };
    if let Ok(cwd) = std::env::current_dir().and_then(std::fs::canonicalize) {
        if cwd.starts_with(&target) {
            bail!(
                "--out {shown}: is the current folder or contains it; scriber replaces its output folder as a whole, \
                 so give a folder of its own, e.g. --out scriber-out"
            );
        }
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(folder), Ok(above)) = (std::fs::metadata(&target), std::fs::metadata(parent)) {
            if folder.dev() != above.dev() {
                bail!(
                    "--out {shown}: is a mount point, which cannot be replaced as a whole; give a folder inside it"
                );
            }
        }
    }
    Ok(target)
}

/// Creates `parent/PREFIXPID-XXXXXXXX`, this process's until the swap: kept (not removed
/// on drop by `tempfile`), since [`OutputSet`] decides its fate.
fn create_staging(parent: &Path, prefix: &str) -> std::io::Result<PathBuf> {
    let name_start = format!("{prefix}{}-", std::process::id());
    let mut builder = tempfile::Builder::new();
    builder.prefix(&name_start).rand_bytes(8);
    // An ordinary folder (0777 less the umask, as `mkdir` makes), not a private one: it
    // becomes the output folder.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o777));
    }
    builder.tempdir_in(parent).map(tempfile::TempDir::keep)
}

/// Removes the staging folders beside the output folder whose process is gone; returns them.
fn remove_leftovers(parent: &Path, prefix: &str) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(parent) else {
        return Vec::new();
    };
    let mut removed = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(rest) = name.to_str().and_then(|n| n.strip_prefix(prefix)) else {
            continue;
        };
        let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        if pid != std::process::id() && !process_alive(pid) {
            let path = entry.path();
            if std::fs::remove_dir_all(&path).is_ok() {
                removed.push(path);
            }
        }
    }
    removed
}

fn process_alive(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Ok(pid) = libc::pid_t::try_from(pid) else {
            return false;
        };
        // SAFETY: signal 0 only checks that the process exists.
        if unsafe { libc::kill(pid, 0) } == 0 {
            return true;
        }
        // EPERM: it exists, under another user.
        std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

/// Recreates in `staging` every entry of `target` that is not a scriber output: files as hard
/// links, folders as folders. Outputs written again keep their old permissions.
fn carry_user_files(target: &Path, staging: &Path, outputs: &[&str]) -> std::io::Result<()> {
    for entry in std::fs::read_dir(target)? {
        let entry = entry?;
        let name = entry.file_name();
        let text = name.to_string_lossy();
        if outputs.contains(&text.as_ref()) {
            // A replaced output keeps the permissions the user gave it.
            let new = staging.join(&name);
            if new.is_file() {
                std::fs::set_permissions(&new, entry.metadata()?.permissions())?;
            }
            continue;
        }
        if text.starts_with(".scriber-") {
            continue;
        }
        link_tree(&entry.path(), &staging.join(&name))?;
    }
    Ok(())
}

fn link_tree(from: &Path, to: &Path) -> std::io::Result<()> {
    let meta = std::fs::symlink_metadata(from)?;
    if meta.is_dir() {
        std::fs::create_dir(to)?;
        for entry in std::fs::read_dir(from)? {
            let entry = entry?;
            link_tree(&entry.path(), &to.join(entry.file_name()))?;
        }
        // The recreated folder keeps its owner (when run as root) and permissions.
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            if let Err(e) = std::os::unix::fs::chown(to, Some(meta.uid()), Some(meta.gid())) {
                if e.kind() != std::io::ErrorKind::PermissionDenied {
                    return Err(e);
                }
            }
        }
        std::fs::set_permissions(to, meta.permissions())
    } else {
        // Links, sockets and pipes are linked as themselves, not followed.
        std::fs::hard_link(from, to)
    }
}

/// Exchanges the two folders atomically.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let a = CString::new(a.as_os_str().as_bytes())?;
    let b = CString::new(b.as_os_str().as_bytes())?;
    // SAFETY: two valid NUL-terminated paths; the raw system call works whatever the C
    // library's version.
    let status = unsafe {
        libc::syscall(
            libc::SYS_renameat2,
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if status == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> std::io::Result<()> {
    Err(std::io::Error::from(std::io::ErrorKind::Unsupported))
}

/// The exchange is not offered here (an old kernel, a filesystem without it).
fn exchange_unsupported(e: &std::io::Error) -> bool {
    #[cfg(unix)]
    if matches!(
        e.raw_os_error(),
        Some(libc::EINVAL) | Some(libc::ENOSYS) | Some(libc::ENOTSUP)
    ) {
        return true;
    }
    e.kind() == std::io::ErrorKind::Unsupported
}

/// On SIGINT or SIGTERM, removes the staging folder (waiting for a swap in progress) and
/// exits with 128 + the signal, as a shell reports it.
fn install_signal_handler() -> Result<()> {
    static INSTALL: Once = Once::new();
    let mut failure = None;
    INSTALL.call_once(|| {
        use signal_hook::consts::{SIGINT, SIGTERM};
        match signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) {
            Ok(mut signals) => {
                std::thread::spawn(move || {
                    if let Some(signal) = signals.forever().next() {
                        let guard = active();
                        if let Some((staging, target)) = guard.as_ref() {
                            // The writer may still add a file while the folder is emptied.
                            for _ in 0..20 {
                                if std::fs::remove_dir_all(staging).is_ok() || !staging.exists() {
                                    break;
                                }
                            }
                            eprintln!("scriber: interrupted; {} is left as it was", target.display());
                        }
                        std::process::exit(128 + signal);
                    }
                });
            }
            Err(e) => failure = Some(e),
        }
    });
    match failure {
        Some(e) => Err(e).context("cannot install the SIGINT/SIGTERM handler"),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder_with(dir: &Path, name: &str, files: &[(&str, &str)]) -> PathBuf {
        let path = dir.join(name);
        std::fs::create_dir(&path).unwrap();
        for (file, text) in files {
            std::fs::write(path.join(file), text).unwrap();
        }
        path
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    /// Both ways of swapping put the new set in place and hand back the old one whole.
    #[test]
    fn exchange_and_rename_aside_swap_the_same_way() {
        for try_exchange in [true, false] {
            let dir = tempfile::tempdir().unwrap();
            let target = folder_with(
                dir.path(),
                "out",
                &[("summary.json", "old"), ("shape.png", "old")],
            );
            let staging = folder_with(dir.path(), ".out.scriber-1-0", &[("summary.json", "new")]);
            let old = swap(&staging, &target, "out", try_exchange).unwrap();
            assert_eq!(names(&target), ["summary.json"], "exchange {try_exchange}");
            assert_eq!(
                std::fs::read_to_string(target.join("summary.json")).unwrap(),
                "new"
            );
            assert_eq!(names(&old), ["shape.png", "summary.json"]);
            assert_eq!(std::fs::read_to_string(old.join("summary.json")).unwrap(), "old");
            assert!(old
                .file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with(".out.scriber-1-0"));
        }
    }

    /// The user's files are linked into the new set, folders included; outputs are not, and
    /// temporary files of earlier versions are dropped.
    #[test]
    fn only_the_users_files_are_carried_over() {
        let dir = tempfile::tempdir().unwrap();
        let target = folder_with(
            dir.path(),
            "out",
            &[
                ("trajectory.csv", "old"),
                ("notes.txt", "mine"),
                (".scriber-abc.csv", "temp"),
            ],
        );
        folder_with(&target, "sketches", &[("idea.txt", "a circle")]);
        let staging = folder_with(dir.path(), "staging", &[("summary.json", "new")]);
        carry_user_files(&target, &staging, &crate::output::names::ALL).unwrap();
        assert_eq!(names(&staging), ["notes.txt", "sketches", "summary.json"]);
        assert_eq!(
            std::fs::read_to_string(staging.join("sketches/idea.txt")).unwrap(),
            "a circle"
        );
        // A hard link: the same file, not a copy.
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            let (a, b) = (
                std::fs::metadata(target.join("notes.txt")).unwrap(),
                std::fs::metadata(staging.join("notes.txt")).unwrap(),
            );
            assert_eq!((a.dev(), a.ino()), (b.dev(), b.ino()));
        }
    }

    /// A run into an existing folder leaves the folder with the permissions the user gave it
    /// (not the staging folder's 0777 less the umask), a user's sub-folder with its own, a
    /// replaced output with its own, and nothing of the previous set or the staging folder.
    #[cfg(unix)]
    #[test]
    fn the_new_set_keeps_the_folders_and_files_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        let set_mode =
            |p: &Path, m: u32| std::fs::set_permissions(p, std::fs::Permissions::from_mode(m)).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let out = folder_with(
            dir.path(),
            "out",
            &[
                ("summary.json", "old"),
                ("shape.png", "old"),
                ("notes.txt", "mine"),
            ],
        );
        let sketches = folder_with(&out, "sketches", &[("idea.txt", "a circle")]);
        set_mode(&sketches, 0o700);
        set_mode(&out.join("summary.json"), 0o600);
        set_mode(&out, 0o750);
        // Distinct from what a new folder gets under any umask that leaves the owner rwx.
        let fresh = folder_with(dir.path(), "fresh", &[]);
        assert_ne!(mode(&fresh), 0o750);

        let set = OutputSet::begin(&out, true).unwrap();
        std::fs::write(set.dir().join("summary.json"), "new").unwrap();
        set_mode(&set.dir().join("summary.json"), 0o644);
        let staging = set.dir().to_path_buf();
        set.commit().unwrap();

        assert_eq!(mode(&out), 0o750, "the output folder keeps its permissions");
        assert_eq!(mode(&out.join("sketches")), 0o700);
        assert_eq!(mode(&out.join("summary.json")), 0o600);
        assert_eq!(std::fs::read_to_string(out.join("summary.json")).unwrap(), "new");
        assert_eq!(names(&out), ["notes.txt", "sketches", "summary.json"]);
        assert!(!staging.exists());
        assert_eq!(names(dir.path()), ["fresh", "out"]);
    }

    #[test]
    fn leftovers_of_dead_processes_are_removed_and_live_ones_kept() {
        let dir = tempfile::tempdir().unwrap();
        // A pid that cannot exist (above the kernel's pid_max of at most 2^22) and ours.
        let dead = folder_with(
            dir.path(),
            ".out.scriber-999999999-00000000",
            &[("trajectory.csv", "x")],
        );
        let ours = format!(".out.scriber-{}-00000000", std::process::id());
        let alive = folder_with(dir.path(), &ours, &[]);
        let other = folder_with(dir.path(), ".other.scriber-999999999-0", &[]);
        let removed = remove_leftovers(dir.path(), ".out.scriber-");
        assert_eq!(removed, std::slice::from_ref(&dead));
        assert!(!dead.exists() && alive.exists() && other.exists());
    }
}
