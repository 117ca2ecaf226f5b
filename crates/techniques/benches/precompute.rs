//! Precomputation benchmarks: SH projection throughput, irradiance / prefilter bake times, AO
//! rays per second. `cargo bench -p shadeloom-techniques --bench precompute`.
//!
//! Throughputs are in elements per second as criterion reports them: texels for SH projection,
//! rays for AO. All use rayon's global pool (every core of the machine).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use shadeloom_assets::MeshData;
use shadeloom_assets::env::{EquirectImage, load_equirect};
use shadeloom_techniques::precompute::ao::{AoBaker, AoOptions};
use shadeloom_techniques::precompute::irradiance::{
    irradiance_cube_brute_force, irradiance_cube_from_sh,
};
use shadeloom_techniques::precompute::prefilter::{PrefilterOptions, prefilter_specular};
use shadeloom_techniques::precompute::sh::{auto_window, project_cube, project_equirect};

fn hdri(name: &str) -> EquirectImage {
    let path = format!("{}/../../assets/hdri/{name}", env!("CARGO_MANIFEST_DIR"));
    match load_equirect(&path) {
        Ok(env) => env.image,
        Err(e) => panic!("benchmark asset {path}: {e}"),
    }
}

fn sh_projection(c: &mut Criterion) {
    let mut g = c.benchmark_group("sh_projection");
    for name in ["courtyard.hdr", "city.hdr"] {
        let env = hdri(name);
        g.throughput(Throughput::Elements((env.width() * env.height()) as u64));
        for order in [2usize, 3] {
            g.bench_function(format!("{name} 1024x512 order {order}"), |b| {
                b.iter(|| project_equirect(black_box(&env), order))
            });
        }
    }
    let cube = hdri("courtyard.hdr").to_cube(256);
    g.throughput(Throughput::Elements((6 * 256 * 256) as u64));
    g.bench_function("courtyard cube 6x256x256 order 2", |b| {
        b.iter(|| project_cube(black_box(&cube), 2))
    });
    g.finish();

    let sh = project_equirect(&hdri("sunrise_256x128.hdr"), 2).expect("order 2");
    c.bench_function("sh_auto_window sunrise", |b| {
        b.iter(|| auto_window(black_box(&sh)))
    });
}

fn irradiance_maps(c: &mut Criterion) {
    let env = hdri("courtyard.hdr");
    let mut g = c.benchmark_group("irradiance_bake");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("brute force 6x16x16 from 1024x512", |b| {
        b.iter(|| irradiance_cube_brute_force(black_box(&env), 16, false))
    });
    let small = hdri("courtyard_256x128.hdr");
    g.bench_function("brute force 6x32x32 from 256x128", |b| {
        b.iter(|| irradiance_cube_brute_force(black_box(&small), 32, false))
    });
    let sh = project_equirect(&env, 2).expect("order 2");
    g.bench_function("from SH9 6x32x32", |b| {
        b.iter(|| irradiance_cube_from_sh(black_box(&sh), 32))
    });
    g.finish();
}

fn prefilter(c: &mut Criterion) {
    let env = hdri("courtyard.hdr");
    let mut g = c.benchmark_group("prefilter_bake");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    for samples in [128u32, 512] {
        let opts = PrefilterOptions {
            samples,
            error_probes: 0,
            ..PrefilterOptions::default()
        };
        g.bench_function(
            format!("6 mips from 128^2, {samples} samples, 1024x512 source"),
            |b| b.iter(|| prefilter_specular(black_box(&env), &opts)),
        );
    }
    g.finish();
}

fn ao(c: &mut Criterion) {
    let mesh = MeshData::baking_benchmark_sphere();
    let mut g = c.benchmark_group("ao_bake");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("bvh build 100k triangles", |b| {
        b.iter(|| AoBaker::new(black_box(&mesh)))
    });
    let baker = match AoBaker::new(&mesh) {
        Ok(b) => b,
        Err(e) => panic!("bvh: {e}"),
    };
    let opts = AoOptions {
        samples: 64,
        ..AoOptions::default()
    };
    g.throughput(Throughput::Elements(mesh.positions.len() as u64 * 64));
    g.bench_function("per vertex, 100k triangles, 64 rays/vertex", |b| {
        b.iter(|| baker.bake_vertices(black_box(&mesh), &opts))
    });

    g.finish();
}

/// Process CPU time (user + system) from /proc/self/stat, in seconds (Linux; USER_HZ = 100).
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = fields.get(11)?.parse().ok()?;
    let stime: f64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

/// The machine these numbers come from is shared: besides criterion's wall-clock throughput,
/// report rays per CPU-second of this process, which other load does not dilute, and that
/// times the core count as what the same cores would give undisturbed.
fn ao_cpu_time_summary(_c: &mut Criterion) {
    let mesh = MeshData::baking_benchmark_sphere();
    let baker = match AoBaker::new(&mesh) {
        Ok(b) => b,
        Err(e) => panic!("bvh: {e}"),
    };
    let opts = AoOptions {
        samples: 256,
        ..AoOptions::default()
    };
    let cpu0 = process_cpu_seconds();
    let wall = std::time::Instant::now();
    let res = baker.bake_vertices(&mesh, &opts).expect("bake");
    let wall = wall.elapsed().as_secs_f64();
    let threads = rayon::current_num_threads();
    match (cpu0, process_cpu_seconds()) {
        (Some(a), Some(b)) if b > a => println!(
            "ao_cpu_time: {} rays in {wall:.2} s wall = {:.2} M rays/s; {:.2} s CPU = {:.2} M rays per \
             CPU-second, x {threads} threads = {:.2} M rays/s if the cores were not shared",
            res.rays,
            res.rays as f64 / wall / 1e6,
            b - a,
            res.rays as f64 / (b - a) / 1e6,
            threads as f64 * res.rays as f64 / (b - a) / 1e6
        ),
        _ => println!(
            "ao_cpu_time: {:.2} M rays/s wall",
            res.rays as f64 / wall / 1e6
        ),
    }
}

criterion_group!(
    benches,
    sh_projection,
    irradiance_maps,
    prefilter,
    ao,
    ao_cpu_time_summary
);
criterion_main!(benches);
