//! `shadeloom-bevy-compose [--package NAME=DIR]... [--flag NAME]... [--constant NAME=VALUE]...
//! ASSET_PATH FILE`: composes the WESL shader `FILE`, loaded by Bevy's asset server at
//! `ASSET_PATH` (e.g. `shaders/brick_wall.wesl`), with the shader modules of the packages
//! (`bevy_pbr` = the crate's `src` directory), and prints the WGSL.
//!
//! The composition is bevy_shader 0.20.1's (`shader_cache.rs`, `ShaderCache::get`, and
//! `shader.rs`, `Shader::from_wesl`), kept step for step:
//! - an asset's module path is `/` joined with its path without the extension, absolute;
//!   an embedded shader `embedded://CRATE/a/b.wesl` (what `load_shader_library!` registers
//!   from `CRATE/src/a/b.wesl`) is the package module `CRATE::a::b`;
//! - `wesl::compile` with `imports`, `condcomp` on, `visibility` off, every other option at
//!   its default (stripping, the escape mangler, sourcemaps);
//! - every shader def is a feature flag (booleans as given, integer defs `true`) and each
//!   integer def is also a `const NAME = VALUE;` of the virtual `constants` module;
//! - the resolver answers `constants` with those constants and a package path whose package
//!   holds a `/` by its last segment.
//!
//! Exit status 1 with wesl's diagnostic on stderr when composition fails.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use wesl::syntax::{ModulePath, PathOrigin};

struct Resolver {
    packages: BTreeMap<String, PathBuf>,
    main_path: ModulePath,
    main_source: String,
    constants_source: String,
}

impl Resolver {
    /// bevy_shader's `ShaderResolver::canonical_path`.
    fn canonical(module_path: &ModulePath) -> ModulePath {
        match &module_path.origin {
            PathOrigin::Package(pkg) if pkg.contains('/') => ModulePath {
                origin: PathOrigin::Package(pkg.rsplit('/').next().unwrap_or(pkg).to_string()),
                components: module_path.components.clone(),
            },
            _ => module_path.clone(),
        }
    }
}

impl wesl::Resolver for Resolver {
    fn resolve_source(
        &self,
        module_path: &ModulePath,
    ) -> Result<Cow<'_, str>, wesl::error::ResolveError> {
        let module_path = Self::canonical(module_path);
        let not_found = |why: &str| {
            wesl::error::ResolveError::ModuleNotFound(module_path.clone(), why.to_string())
        };
        if module_path.origin == PathOrigin::Package("constants".into())
            && module_path.components.is_empty()
        {
            return Ok(Cow::Borrowed(&self.constants_source));
        }
        if module_path == self.main_path {
            return Ok(Cow::Borrowed(&self.main_source));
        }
        let PathOrigin::Package(pkg) = &module_path.origin else {
            return Err(not_found("no shader registered for this module path"));
        };
        let dir = self
            .packages
            .get(pkg)
            .ok_or_else(|| not_found("no shader registered for this module path"))?;
        let mut file = dir.clone();
        for c in &module_path.components {
            file.push(c);
        }
        file.set_extension("wesl");
        std::fs::read_to_string(&file)
            .map(Cow::Owned)
            .map_err(|_| not_found("no shader registered for this module path"))
    }

    fn canonical_path(&self, module_path: &ModulePath) -> ModulePath {
        Self::canonical(module_path)
    }

    fn display_name(&self, module_path: &ModulePath) -> Option<String> {
        Some(Self::canonical(module_path).to_string())
    }
}

/// `Shader::from_wesl`'s import path of an asset at `path`, as a module path.
fn asset_module_path(path: &str) -> ModulePath {
    let path = Path::new("/").join(path).with_extension("");
    ModulePath {
        origin: PathOrigin::Absolute,
        components: path
            .to_string_lossy()
            .replace('\\', "/")
            .split('/')
            .filter(|c| !c.is_empty())
            .map(str::to_string)
            .collect(),
    }
}

fn run() -> Result<String, String> {
    let mut packages = BTreeMap::new();
    let mut options = wesl::CompileOptions {
        imports: true,
        condcomp: true,
        visibility: false,
        ..Default::default()
    };
    let mut constants = BTreeMap::new();
    let mut positional = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |what: &str| args.next().ok_or(format!("{arg} needs {what}"));
        match arg.as_str() {
            "--package" => {
                let v = value("NAME=DIR")?;
                let (name, dir) = v
                    .split_once('=')
                    .ok_or(format!("--package {v}: NAME=DIR"))?;
                packages.insert(name.to_string(), PathBuf::from(dir));
            }
            "--flag" => {
                let v = value("NAME or NAME=false")?;
                match v.split_once('=') {
                    Some((name, "false")) => {
                        options.features.flags.insert(name.into(), false.into())
                    }
                    _ => options.features.flags.insert(v, true.into()),
                };
            }
            "--constant" => {
                let v = value("NAME=VALUE")?;
                let (name, n) = v
                    .split_once('=')
                    .ok_or(format!("--constant {v}: NAME=VALUE"))?;
                options.features.flags.insert(name.to_string(), true.into());
                constants.insert(name.to_string(), n.to_string());
            }
            _ => positional.push(arg),
        }
    }
    let [asset_path, file] = positional.as_slice() else {
        return Err("usage: shadeloom-bevy-compose [options] ASSET_PATH FILE".into());
    };
    let main_source = std::fs::read_to_string(file).map_err(|e| format!("{file}: {e}"))?;
    let constants_source: String = constants
        .iter()
        .map(|(name, value)| format!("const {name} = {value};\n"))
        .collect();
    let main_path = asset_module_path(asset_path);
    let resolver = Resolver {
        packages,
        main_path: main_path.clone(),
        main_source,
        constants_source,
    };
    wesl::compile(&main_path, &options, &resolver)
        .map(|compiled| compiled.to_string())
        .map_err(|e| e.diagnostic().render_plain())
}

fn main() {
    match run() {
        Ok(wgsl) => print!("{wgsl}"),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
