//! Bounds on what hostile or broken input may cost. Every reader checks its input against a
//! [`Limits`] *before* allocating for it (file sizes from metadata, image sizes from headers,
//! node counts before subgraph expansion), and a breach is a [`LimitError`] that names the
//! limit, the value met and how to raise it. The defaults are far above any real material,
//! texture or mesh of this project and far below what exhausts a 4 GB address space.

/// The limits every loader in the workspace honours. `Limits::default()` documents the
/// defaults; the CLI sets each field from a `--max-...` flag of the same name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Bytes of any one input file (mesh, image, glTF buffer). Default 512 MiB.
    pub max_file_bytes: u64,
    /// Bytes of a RON material file. Default 16 MiB.
    pub max_material_bytes: u64,
    /// Nesting depth of brackets in a RON material file. Default 128 (real files use 6).
    pub max_nesting: usize,
    /// Nodes of a material after subgraph expansion (counting every node built while
    /// expanding). Default 250,000.
    pub max_nodes: usize,
    /// Subgraphs inside subgraphs. Default 16.
    pub max_subgraph_depth: usize,
    /// Characters of a node id, port, parameter, kind or other name. Default 256.
    pub max_identifier_len: usize,
    /// Width or height of an image (textures, environments, render targets). Default 8192.
    pub max_image_dimension: u32,
    /// Bytes of one decoded image, in the form the loader keeps it (e.g. 16 bytes per texel
    /// for float RGBA). Default 512 MiB.
    pub max_image_bytes: u64,
    /// Vertices of a mesh (after glTF instancing). Default 20,000,000.
    pub max_vertices: usize,
    /// Triangles of a mesh (after glTF instancing). Default 20,000,000.
    pub max_triangles: usize,
    /// Bytes of one line of an OBJ file. Default 64 KiB.
    pub max_line_bytes: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_file_bytes: 512 << 20,
            max_material_bytes: 16 << 20,
            max_nesting: 128,
            max_nodes: 250_000,
            max_subgraph_depth: 16,
            max_identifier_len: 256,
            max_image_dimension: 8192,
            max_image_bytes: 512 << 20,
            max_vertices: 20_000_000,
            max_triangles: 20_000_000,
            max_line_bytes: 64 << 10,
        }
    }
}

/// Which limit an input exceeded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    FileBytes,
    MaterialBytes,
    Nesting,
    Nodes,
    SubgraphDepth,
    IdentifierLen,
    ImageDimension,
    ImageBytes,
    Vertices,
    Triangles,
    LineBytes,
}

impl Limit {
    /// The field of [`Limits`] (and, with dashes, the CLI flag `--max-...`).
    pub fn field(self) -> &'static str {
        match self {
            Limit::FileBytes => "max_file_bytes",
            Limit::MaterialBytes => "max_material_bytes",
            Limit::Nesting => "max_nesting",
            Limit::Nodes => "max_nodes",
            Limit::SubgraphDepth => "max_subgraph_depth",
            Limit::IdentifierLen => "max_identifier_len",
            Limit::ImageDimension => "max_image_dimension",
            Limit::ImageBytes => "max_image_bytes",
            Limit::Vertices => "max_vertices",
            Limit::Triangles => "max_triangles",
            Limit::LineBytes => "max_line_bytes",
        }
    }
    /// The command-line flag that raises it.
    pub fn flag(self) -> String {
        format!("--{}", self.field().replace('_', "-"))
    }
    /// The limit's value in `limits`.
    pub fn value(self, limits: &Limits) -> u64 {
        match self {
            Limit::FileBytes => limits.max_file_bytes,
            Limit::MaterialBytes => limits.max_material_bytes,
            Limit::Nesting => limits.max_nesting as u64,
            Limit::Nodes => limits.max_nodes as u64,
            Limit::SubgraphDepth => limits.max_subgraph_depth as u64,
            Limit::IdentifierLen => limits.max_identifier_len as u64,
            Limit::ImageDimension => u64::from(limits.max_image_dimension),
            Limit::ImageBytes => limits.max_image_bytes,
            Limit::Vertices => limits.max_vertices as u64,
            Limit::Triangles => limits.max_triangles as u64,
            Limit::LineBytes => limits.max_line_bytes as u64,
        }
    }
}

/// An input over one of the [`Limits`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "{what} is {found}, over the limit of {limit} (`{}`); raise it with `{}` or `Limits::{}`",
    .which.field(), .which.flag(), .which.field()
)]
pub struct LimitError {
    pub which: Limit,
    /// What was measured, e.g. "the image's width".
    pub what: String,
    pub found: u64,
    pub limit: u64,
}

impl Limits {
    /// `Ok` when `found <= ` the limit `which`, else the error describing `what`.
    pub fn check(
        &self,
        which: Limit,
        what: impl Into<String>,
        found: u64,
    ) -> Result<(), LimitError> {
        let limit = which.value(self);
        if found <= limit {
            Ok(())
        } else {
            Err(LimitError {
                which,
                what: what.into(),
                found,
                limit,
            })
        }
    }

    /// Checks an image's dimensions and decoded size (`bytes_per_texel` as stored) from its
    /// header, before anything is decoded.
    pub fn check_image(
        &self,
        name: &str,
        width: u32,
        height: u32,
        bytes_per_texel: u64,
    ) -> Result<(), LimitError> {
        self.check(
            Limit::ImageDimension,
            format!("the width of `{name}`"),
            width.into(),
        )?;
        self.check(
            Limit::ImageDimension,
            format!("the height of `{name}`"),
            height.into(),
        )?;
        self.check(
            Limit::ImageBytes,
            format!("the decoded size of `{name}` ({width}x{height}) in bytes"),
            u64::from(width) * u64::from(height) * bytes_per_texel,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_limit_and_the_flag() {
        let limits = Limits::default();
        assert!(limits.check(Limit::Nodes, "nodes", 250_000).is_ok());
        let e = limits
            .check(Limit::Nodes, "the node count", 250_001)
            .unwrap_err();
        let text = e.to_string();
        assert!(text.contains("250001"), "{text}");
        assert!(text.contains("`max_nodes`"), "{text}");
        assert!(text.contains("--max-nodes"), "{text}");
        let e = limits.check_image("big.png", 11000, 11000, 4).unwrap_err();
        assert_eq!(e.which, Limit::ImageDimension);
        let e = limits.check_image("deep.png", 7900, 7900, 16).unwrap_err();
        assert_eq!(e.which, Limit::ImageBytes);
        assert!(limits.check_image("ok.png", 8192, 4096, 12).is_ok());
    }
}
