//! The Pareto front against its definition, and charts of fixed rows read back pixel by pixel.

use super::*;

#[test]
fn the_front_keeps_exactly_the_undominated_points_in_cost_order() {
    let points = [
        (10.0, 0.5),          // 0: cheapest: on the front
        (20.0, 0.6),          // 1: dearer and worse than 0: off
        (20.0, 0.1),          // 2: on
        (15.0, 0.3),          // 3: on (between 0 and 2)
        (30.0, 0.1),          // 4: as good as 2 but dearer: off
        (40.0, 0.01),         // 5: on
        (f64::NAN, 0.0),      // 6: not finite: left out
        (15.0, 0.3),          // 7: equal to 3: the first is kept
        (5.0, f64::INFINITY), // 8: unbounded error: left out
    ];
    assert_eq!(pareto_front(&points), vec![0, 3, 2, 5]);
    // A front that only looked at error, or at cost, would be different.
    assert_ne!(pareto_front(&points), vec![5]);
    assert!(pareto_front(&[]).is_empty());
    assert_eq!(pareto_front(&[(1.0, 1.0)]), vec![0]);
    // Same cost: only the more accurate one.
    assert_eq!(pareto_front(&[(3.0, 2.0), (3.0, 1.0)]), vec![1]);
}

/// No point of the front is dominated, and every point left out is dominated by one on it
/// (checked against the definition over generated point sets).
#[test]
fn the_front_matches_the_definition_of_dominance() {
    let mut state = 0x1234_5678_u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 33) % 8) as f64
    };
    for _ in 0..200 {
        let points: Vec<(f64, f64)> = (0..12).map(|_| (next(), next())).collect();
        let front = pareto_front(&points);
        let dominates =
            |a: (f64, f64), b: (f64, f64)| a.0 <= b.0 && a.1 <= b.1 && (a.0 < b.0 || a.1 < b.1);
        for (i, p) in points.iter().enumerate() {
            let dominated = points.iter().any(|q| dominates(*q, *p));
            let duplicate_of_front = front.iter().any(|&k| k != i && points[k] == *p);
            assert_eq!(
                front.contains(&i),
                !dominated && !duplicate_of_front,
                "{points:?} -> {front:?} at {i}"
            );
        }
        assert!(front.windows(2).all(|w| points[w[0]].0 < points[w[1]].0));
    }
}

fn fixed() -> ChartData {
    let point = |label: &str, error, instructions, gpu_ms| ChartPoint {
        label: label.into(),
        error: Some(error),
        instructions: Some(instructions),
        gpu_ms: Some(gpu_ms),
    };
    ChartData {
        id: "fixed".into(),
        title: "fixed rows".into(),
        error_name: "mean rel err".into(),
        unit: Unit::Relative,
        points: vec![
            point("cheap", 0.2, 300.0, 0.4),
            point("middle", 0.02, 450.0, 0.7),
            point("dominated", 0.3, 500.0, 0.9),
            point("exact", 0.0005, 900.0, 2.0),
            ChartPoint {
                label: "unbounded".into(),
                error: None,
                instructions: Some(200.0),
                gpu_ms: Some(0.2),
            },
        ],
    }
}

fn pixel(chart: &ChartImage, x: i32, y: i32) -> [u8; 3] {
    let i = 3 * (y as usize * chart.width as usize + x as usize);
    [chart.rgb[i], chart.rgb[i + 1], chart.rgb[i + 2]]
}

/// A chart from fixed rows: the PNG decodes at the chart's size, every finite point is
/// drawn (in the front's colour exactly where it is on the front), the front's staircase
/// is drawn between its corners, and the error axis is logarithmic (three decades).
#[test]
fn a_chart_of_fixed_rows_draws_its_points_and_front() {
    let data = fixed();
    let chart = render(&data).expect("render");
    let png = encode_png(&chart, "fixed").expect("png");
    let decoded = image::load_from_memory(&png).expect("decode").to_rgb8();
    assert_eq!(decoded.dimensions(), (WIDTH, HEIGHT));
    assert_eq!(
        decoded.as_raw(),
        &chart.rgb,
        "the PNG holds the drawn pixels"
    );
    let bg = [BACKGROUND.0, BACKGROUND.1, BACKGROUND.2];
    // Four finite points in each of the two panels; "unbounded" is not drawn.
    assert_eq!(chart.points.len(), 8);
    assert!(chart.points.iter().all(|p| p.1 != 4));
    for &(panel, i, x, y) in &chart.points {
        let on_front = data.points[i].label != "dominated";
        let want = if on_front { FRONT } else { POINT };
        assert_eq!(
            pixel(&chart, x, y),
            [want.0, want.1, want.2],
            "panel {panel} point {}",
            data.points[i].label
        );
    }
    // Less error is higher up, and the axis is logarithmic: `middle` (0.02) sits where
    // log10 puts it between `cheap` (0.2) and `exact` (5e-4), 1/2.6 of the way (a linear
    // axis would put it 0.9 of the way).
    let ys: Vec<i32> = chart
        .points
        .iter()
        .filter(|p| p.0 == 0)
        .map(|p| p.3)
        .collect();
    let (cheap, middle, exact) = (ys[0], ys[1], ys[3]);
    assert!(exact - cheap > (HEIGHT as i32) / 3, "{ys:?}");
    let at = f64::from(middle - cheap) / f64::from(exact - cheap);
    assert!((at - 1.0 / 2.6).abs() < 0.03, "{ys:?}: {at}");
    for corners in &chart.front {
        // cheap, middle, exact: 3 points, 2 inner corners, 1 tail.
        assert_eq!(corners.len(), 6, "{corners:?}");
        for w in corners.windows(2) {
            // A point half-way along each staircase segment is red.
            let (mx, my) = ((w[0].0 + w[1].0) / 2, (w[0].1 + w[1].1) / 2);
            assert_eq!(pixel(&chart, mx, my), [FRONT.0, FRONT.1, FRONT.2], "{w:?}");
        }
    }
    // Text was drawn (the title and labels darken pixels outside the plotted marks).
    let dark = chart
        .rgb
        .chunks(3)
        .filter(|p| p[0] < 80 && p[1] < 80 && p[2] < 80)
        .count();
    assert!(dark > 2000, "{dark}");
    assert_ne!(pixel(&chart, 1, 1), [0, 0, 0]);
    assert_eq!(pixel(&chart, 1, 1), bg);
}

#[test]
fn a_linear_axis_where_errors_span_less_than_a_decade() {
    match ErrorAxis::for_values(&[0.2, 0.5, 1.0]) {
        // Zoomed: 15% of the span either side, not below 0.
        ErrorAxis::Linear { min, max } => {
            assert!((min - 0.08).abs() < 1e-12 && (max - 1.12).abs() < 1e-12);
        }
        _ => panic!("linear axis expected"),
    }
    match ErrorAxis::for_values(&[0.0, 1e-4, 0.1]) {
        ErrorAxis::Log { floor, lo, hi } => {
            assert!((floor - 1e-5).abs() < 1e-12);
            assert!(lo < -5.0 && hi > -1.0);
        }
        _ => panic!("log axis expected"),
    }
}
