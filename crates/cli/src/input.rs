//! What every command shares about untrusted input and its own outputs: the `--max-...` limit
//! flags and asset roots, header checks before a file is decoded, and outputs that can never
//! destroy an input (same-file checks by canonical path and inode, atomic writes).

use clap::Args;
use shadeloom_core::Limits;
use shadeloom_core::input::{self, AssetRoots};
use shadeloom_core::limits::Limit;
use std::io::Write as _;
use std::path::{Path, PathBuf};

type BoxError = Box<dyn std::error::Error>;

/// Limits on input (defaults in `shadeloom_core::Limits` and README "Limits") and where files
/// named inside materials and models may come from.
#[derive(Debug, Clone, Default, Args)]
pub struct InputArgs {
    /// Largest input file in bytes (meshes, images, glTF buffers) [default: 512 MiB].
    #[arg(long)]
    pub max_file_bytes: Option<u64>,
    /// Largest material file in bytes [default: 16 MiB].
    #[arg(long)]
    pub max_material_bytes: Option<u64>,
    /// Deepest bracket nesting in a material file [default: 128].
    #[arg(long)]
    pub max_nesting: Option<usize>,
    /// Most nodes after subgraph expansion [default: 250000].
    #[arg(long)]
    pub max_nodes: Option<usize>,
    /// Deepest subgraph nesting [default: 16].
    #[arg(long)]
    pub max_subgraph_depth: Option<usize>,
    /// Longest name (node id, port, key) in characters [default: 256].
    #[arg(long)]
    pub max_identifier_len: Option<usize>,
    /// Largest image width or height, for textures, environments and --size [default: 8192].
    #[arg(long)]
    pub max_image_dimension: Option<u32>,
    /// Largest decoded image in bytes [default: 512 MiB].
    #[arg(long)]
    pub max_image_bytes: Option<u64>,
    /// Most mesh vertices [default: 20000000].
    #[arg(long)]
    pub max_vertices: Option<usize>,
    /// Most mesh triangles [default: 20000000].
    #[arg(long)]
    pub max_triangles: Option<usize>,
    /// Longest OBJ line in bytes [default: 65536].
    #[arg(long)]
    pub max_line_bytes: Option<usize>,
    /// Another directory texture sources and glTF URIs may name (repeatable); the material's
    /// or model's own directory is always one.
    #[arg(long = "asset-root")]
    pub asset_roots: Vec<PathBuf>,
    /// Let texture sources and glTF URIs name any file (trusted input only).
    #[arg(long)]
    pub allow_any_path: bool,
}

impl InputArgs {
    pub fn limits(&self) -> Limits {
        let d = Limits::default();
        Limits {
            max_file_bytes: self.max_file_bytes.unwrap_or(d.max_file_bytes),
            max_material_bytes: self.max_material_bytes.unwrap_or(d.max_material_bytes),
            max_nesting: self.max_nesting.unwrap_or(d.max_nesting),
            max_nodes: self.max_nodes.unwrap_or(d.max_nodes),
            max_subgraph_depth: self.max_subgraph_depth.unwrap_or(d.max_subgraph_depth),
            max_identifier_len: self.max_identifier_len.unwrap_or(d.max_identifier_len),
            max_image_dimension: self.max_image_dimension.unwrap_or(d.max_image_dimension),
            max_image_bytes: self.max_image_bytes.unwrap_or(d.max_image_bytes),
            max_vertices: self.max_vertices.unwrap_or(d.max_vertices),
            max_triangles: self.max_triangles.unwrap_or(d.max_triangles),
            max_line_bytes: self.max_line_bytes.unwrap_or(d.max_line_bytes),
        }
    }

    /// Roots for files named inside `referrer` (its directory first).
    pub fn roots(&self, referrer: &Path) -> AssetRoots {
        let base = referrer
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        self.asset_roots
            .iter()
            .fold(AssetRoots::new(base), |r, root| r.with_root(root))
            .allow_any_path(self.allow_any_path)
    }
}

/// Checks an image file before anything decodes it: a regular file within the size limit
/// whose header declares dimensions within the limits (`bytes_per_texel` as it will be kept).
pub fn check_image_file(
    path: &Path,
    limits: &Limits,
    bytes_per_texel: u64,
) -> Result<(), BoxError> {
    let file = input::open_bounded(path, Limit::FileBytes, limits.max_file_bytes)?;
    let reader = image::ImageReader::new(std::io::BufReader::new(file)).with_guessed_format()?;
    if reader.format().is_none() {
        // Not a format the image crate knows (the loader reports that in its own words).
        return Ok(());
    }
    let (w, h) = reader
        .into_dimensions()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    limits.check_image(&path.display().to_string(), w, h, bytes_per_texel)?;
    Ok(())
}

/// The identity of an existing file, or of the file a missing path would create.
fn identity(path: &Path) -> Option<PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Some(p);
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    let dir = parent.unwrap_or(Path::new(".")).canonicalize().ok()?;
    Some(dir.join(path.file_name()?))
}

/// Refuses outputs that are an input or each other (canonical path, and inode for hard links).
pub fn check_outputs(inputs: &[&Path], outputs: &[&Path]) -> Result<(), BoxError> {
    for (i, out) in outputs.iter().enumerate() {
        for input in inputs {
            let same_inode = same_file::is_same_file(out, input).unwrap_or(false);
            if same_inode || (identity(out).is_some() && identity(out) == identity(input)) {
                return Err(format!(
                    "output `{}` is the input `{}`: refusing to overwrite it",
                    out.display(),
                    input.display()
                )
                .into());
            }
        }
        for other in &outputs[..i] {
            if identity(out).is_some() && identity(out) == identity(other) {
                return Err(format!("two outputs are the same file `{}`", out.display()).into());
            }
        }
    }
    Ok(())
}

/// A temporary file beside `path`, moved onto it only by [`Staged::commit`]: a failure on the
/// way never leaves a partial output (or a clobbered input) behind.
pub struct Staged {
    temp: tempfile::NamedTempFile,
    path: PathBuf,
}

impl Staged {
    /// `suffix` keeps the extension for writers that choose a format by it (e.g. `.png`).
    pub fn new(path: &Path) -> Result<Self, BoxError> {
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let suffix = path
            .extension()
            .map(|e| format!(".{}", e.to_string_lossy()))
            .unwrap_or_default();
        // 0o666 less the umask, as a plain `File::create` would: tempfile's private 0o600
        // would otherwise become the output's mode after the rename.
        let mode = <std::fs::Permissions as std::os::unix::fs::PermissionsExt>::from_mode(0o666);
        let temp = tempfile::Builder::new()
            .prefix(".shadeloom-")
            .suffix(&suffix)
            .permissions(mode)
            .tempfile_in(dir)
            .map_err(|e| format!("cannot write in {}: {e}", dir.display()))?;
        Ok(Staged {
            temp,
            path: path.to_path_buf(),
        })
    }
    pub fn with_bytes(path: &Path, bytes: &[u8]) -> Result<Self, BoxError> {
        let mut s = Self::new(path)?;
        s.temp
            .write_all(bytes)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        Ok(s)
    }
    pub fn temp_path(&self) -> &Path {
        self.temp.path()
    }
    pub fn commit(self) -> Result<(), BoxError> {
        let path = self.path;
        self.temp
            .persist(&path)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        Ok(())
    }
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), BoxError> {
    Staged::with_bytes(path, bytes)?.commit()
}

/// Range check for a numeric option, before anything is written.
pub fn in_range<T: PartialOrd + std::fmt::Display + Copy>(
    flag: &str,
    value: T,
    lo: T,
    hi: T,
) -> Result<(), BoxError> {
    if value >= lo && value <= hi {
        Ok(())
    } else {
        Err(format!("{flag} {value} is outside {lo}..={hi}").into())
    }
}

/// A finite, positive number (NaN and infinities refused).
pub fn positive_finite(flag: &str, value: f32) -> Result<(), BoxError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(format!("{flag} {value} must be a finite number above 0").into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_never_name_an_input() {
        let dir = std::env::temp_dir().join(format!("shadeloom-cli-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp");
        let input = dir.join("m.ron");
        std::fs::write(&input, "x").expect("write");
        let link = dir.join("hard.ron");
        std::fs::hard_link(&input, &link).expect("hard link");
        let dotted = dir.join(".").join("m.ron");
        for out in [&input, &link, &dotted] {
            assert!(
                check_outputs(&[&input], &[out]).is_err(),
                "{}",
                out.display()
            );
        }
        let fresh = dir.join("out.wgsl");
        assert!(check_outputs(&[&input], &[&fresh]).is_ok());
        assert!(check_outputs(&[&input], &[&fresh, &fresh]).is_err());
        write_atomic(&fresh, b"ok").expect("write");
        assert_eq!(std::fs::read(&fresh).expect("read"), b"ok");
        // A staged file that is never committed leaves nothing behind.
        let staged = Staged::with_bytes(&dir.join("never.png"), b"x").expect("stage");
        let temp = staged.temp_path().to_path_buf();
        assert!(temp.extension().is_some_and(|e| e == "png"));
        drop(staged);
        assert!(!temp.exists() && !dir.join("never.png").exists());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn ranges_refuse_nan_and_out_of_range_values() {
        assert!(positive_finite("--max-distance", f32::NAN).is_err());
        assert!(positive_finite("--max-distance", -5.0).is_err());
        assert!(positive_finite("--max-distance", 2.0).is_ok());
        assert!(in_range("--levels", 100_000usize, 1, 16).is_err());
        assert!(in_range("--levels", 6usize, 1, 16).is_ok());
    }
}
