//! Watching the material file and the textures it reads, and turning a burst of saves into one
//! reload.
//!
//! The watcher watches the *folders* of the files (not the files): editors often save by
//! writing a new file and renaming it over the old one, which ends a watch on the old inode.
//! Events are matched against the watched file paths by folder and name.

use notify::{RecommendedWatcher, RecursiveMode, Watcher};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Why files cannot be watched.
#[derive(Debug, thiserror::Error)]
#[error("cannot watch `{path}`: {source}")]
pub struct WatchError {
    path: PathBuf,
    #[source]
    source: notify::Error,
}

/// The files one material depends on, watched through their folders.
pub struct FileWatch {
    watcher: RecommendedWatcher,
    folders: BTreeSet<PathBuf>,
    /// Shared with the watcher's thread, which filters events by it.
    files: Arc<Mutex<BTreeSet<PathBuf>>>,
}

impl std::fmt::Debug for FileWatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FileWatch")
            .field("folders", &self.folders)
            .finish_non_exhaustive()
    }
}

/// `path` as events name it: the folder made absolute and canonical (symlinks resolved), the
/// file name kept (the file may be missing between a delete and a rename).
pub fn watch_key(path: &Path) -> PathBuf {
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let folder = folder.canonicalize().unwrap_or(folder);
    match path.file_name() {
        Some(name) => folder.join(name),
        None => folder,
    }
}

impl FileWatch {
    /// A watcher that calls `on_change` (from its own thread) for every change of a watched
    /// file.
    pub fn new(on_change: impl Fn() + Send + 'static) -> Result<Self, WatchError> {
        let files = Arc::new(Mutex::new(BTreeSet::<PathBuf>::new()));
        let shared = files.clone();
        let watcher = notify::recommended_watcher(move |event: notify::Result<notify::Event>| {
            let relevant = match &event {
                // The folder itself went away or events were dropped: reload to find out.
                Err(_) => true,
                Ok(e) if e.kind.is_access() => false,
                Ok(e) => shared
                    .lock()
                    .is_ok_and(|files| e.paths.iter().any(|p| files.contains(p))),
            };
            if relevant {
                on_change();
            }
        })
        .map_err(|source| WatchError {
            path: PathBuf::new(),
            source,
        })?;
        Ok(FileWatch {
            watcher,
            folders: BTreeSet::new(),
            files,
        })
    }

    /// Watches exactly `files` from now on (folders no longer needed are dropped).
    pub fn set_files(
        &mut self,
        files: impl IntoIterator<Item = PathBuf>,
    ) -> Result<(), WatchError> {
        let files: BTreeSet<PathBuf> = files.into_iter().map(|f| watch_key(&f)).collect();
        let folders: BTreeSet<PathBuf> = files
            .iter()
            .filter_map(|f| f.parent().map(Path::to_path_buf))
            .collect();
        for gone in self.folders.difference(&folders) {
            let _ = self.watcher.unwatch(gone);
        }
        for new in folders.difference(&self.folders) {
            self.watcher
                .watch(new, RecursiveMode::NonRecursive)
                .map_err(|source| WatchError {
                    path: new.clone(),
                    source,
                })?;
        }
        self.folders = folders;
        if let Ok(mut shared) = self.files.lock() {
            *shared = files;
        }
        Ok(())
    }
}

/// Trailing-edge debounce: a reload is due once `quiet` has passed since the *last* change, so
/// a burst of saves (truncate, write, close, rename, repeated) reloads once, after the final
/// bytes are on disk. (A fixed-period batcher would split a burst that straddles a period.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Debounce {
    quiet: Duration,
    last_change: Option<Instant>,
}

impl Debounce {
    pub fn new(quiet: Duration) -> Self {
        Debounce {
            quiet,
            last_change: None,
        }
    }

    pub fn change(&mut self, now: Instant) {
        self.last_change = Some(now);
    }

    /// When the pending reload becomes due (None when nothing changed).
    pub fn deadline(&self) -> Option<Instant> {
        self.last_change.map(|t| t + self.quiet)
    }

    /// True once when a reload is due; clears the pending change.
    pub fn take_due(&mut self, now: Instant) -> bool {
        match self.deadline() {
            Some(d) if now >= d => {
                self.last_change = None;
                true
            }
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_burst_reloads_once_after_the_last_change() {
        let t0 = Instant::now();
        let ms = Duration::from_millis;
        let mut d = Debounce::new(ms(100));
        assert!(!d.take_due(t0));
        assert_eq!(d.deadline(), None);
        // Saves every 30 ms for 300 ms: never quiet for 100 ms until the last one.
        for i in 0..10 {
            d.change(t0 + ms(30 * i));
            assert!(!d.take_due(t0 + ms(30 * i + 29)));
        }
        assert_eq!(d.deadline(), Some(t0 + ms(370)));
        assert!(!d.take_due(t0 + ms(369)));
        assert!(d.take_due(t0 + ms(370)));
        assert!(!d.take_due(t0 + ms(1000)), "one reload per burst");
    }
}
