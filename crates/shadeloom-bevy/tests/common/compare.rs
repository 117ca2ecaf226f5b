//! Picture comparison for tests/lit.rs: how many pixels differ by more than a tolerance, the
//! worst and mean difference, and how many pixels are drawn on both sides (a comparison of two
//! empty pictures proves nothing).

/// The clear colour: a pixel of it is not drawn.
pub const CLEAR: [u8; 4] = [0, 0, 0, 255];

pub struct Compared {
    pub over: usize,
    pub worst: u8,
    pub mean: f64,
    pub drawn: usize,
}

pub fn compare(a: &[u8], b: &[u8], tolerance: u8) -> Compared {
    let drawn = |p: &[u8]| p != CLEAR;
    let mut over = 0;
    let mut worst = 0;
    let mut sum = 0u64;
    let mut both_drawn = 0;
    for (pa, pb) in a.chunks(4).zip(b.chunks(4)) {
        if drawn(pa) && drawn(pb) {
            both_drawn += 1;
        }
        let d = pa
            .iter()
            .zip(pb)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap();
        sum += pa
            .iter()
            .zip(pb)
            .map(|(x, y)| u64::from(x.abs_diff(*y)))
            .sum::<u64>();
        worst = worst.max(d);
        if d > tolerance {
            over += 1;
        }
    }
    Compared {
        over,
        worst,
        mean: sum as f64 / a.len() as f64,
        drawn: both_drawn,
    }
}
