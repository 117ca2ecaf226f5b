//! The RON material loader on arbitrary text: never a panic, a hang or an unbounded
//! allocation; whatever loads also compiles or fails with an error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fuzz_target!(|data: &[u8]| {
    static REGISTRY: OnceLock<shadeloom_core::Registry> = OnceLock::new();
    let registry = REGISTRY.get_or_init(shadeloom_techniques::registry);
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let limits = shadeloom_core::Limits::default();
    if let Ok(graph) = shadeloom_core::material::load_str_with(text, "fuzz.ron", registry, &limits) {
        let _ = shadeloom_core::compile(&graph, &shadeloom_core::SceneInfo::default());
    }
});
