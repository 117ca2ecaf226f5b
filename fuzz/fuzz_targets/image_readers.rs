//! The image readers on arbitrary bytes: `.hdr` / `.exr` environments (from memory) and
//! PNG / DDS / KTX2 / HDR / EXR textures (through a file, as materials name them), the
//! first byte choosing the extension. Default limits: no input may allocate past them.
#![no_main]

use libfuzzer_sys::fuzz_target;
use shadeloom_assets::env::{NonFinitePolicy, decode_rgb};
use shadeloom_core::ColorSpace;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, bytes)) = data.split_first() else {
        return;
    };
    let _ = decode_rgb(bytes, "fuzz", NonFinitePolicy::ReplaceWithZero);
    let ext = ["png", "dds", "ktx2", "hdr", "exr", "jpg"][selector as usize % 6];
    let path = std::env::temp_dir().join(format!("shadeloom-fuzz-{}.{ext}", std::process::id()));
    if std::fs::write(&path, bytes).is_ok() {
        let space = if selector & 0x80 != 0 { ColorSpace::Linear } else { ColorSpace::Srgb };
        let _ = shadeloom_assets::texture::load_2d(&path, space);
        let _ = shadeloom_assets::texture::load_cube(&path, space);
    }
});
