//! §1.4 — `sampling::WindowedDistribution2D`: a piecewise-constant density sampled within
//! any box by a summed-area table. Each window is a warp that `testing::verify` checks;
//! window integrals agree with a direct sum over the cells it overlaps; a cell-aligned
//! window's density is that of a `Distribution2D` built from the sub-table (another
//! route); and an 8K sky's table keeps a small window's integral.

mod common;

use glam::Vec2;
use pathmath::sampling::{Distribution2D, Warp, WindowedDistribution2D};
use pathmath::testing::Checks;
use rand::RngExt;

/// A `w × h` table of weights spanning four decades, with a band of zero columns (x ∈
/// [10, 14)) and one zero row: windows then cross cells with no density.
fn table_of(w: usize, h: usize, stream: u64) -> (Vec<f32>, usize, usize) {
    let mut rng = common::rng(stream);
    let f = (0..w * h)
        .map(|k| {
            let (x, y) = (k % w, k / w);
            if (10..14).contains(&x) || y == 7 {
                0.0
            } else {
                10f32.powf(4.0 * rng.random::<f32>() - 2.0)
            }
        })
        .collect();
    (f, w, h)
}

/// 37 × 23: no cell edge on any grid a test uses.
fn table() -> (Vec<f32>, usize, usize) {
    table_of(37, 23, 900)
}

/// 48 × 24, whose cell edges the harness's χ² grid can hold: see the next test.
fn aligned_table() -> (Vec<f32>, usize, usize) {
    table_of(48, 24, 905)
}

/// Four windows through every check of `verify` but the round trip (no inverse is
/// offered) and positivity (a window that crosses the zero band samples no point there,
/// and the harness's square edges map onto the box's edges, which can lie in it): the
/// whole square; a box cutting cells on all four sides; a box inside one cell; a box
/// half in the zero band. χ² at 10⁶ samples, α = 1 % over the four.
///
/// The harness integrates each χ² cell's expected count by the midpoint rule on 6 × 6
/// sub-cells (288 per axis of a window), exact for a piecewise-constant density only if
/// the density's jumps fall on sub-cell edges; elsewhere its error is about the jump over
/// the sub-cell count (on a 37 × 23 table with windows at arbitrary coordinates χ² came
/// out at 3303 on 1871 dof for a right sampler). So the table is 48 × 24 and each cutting
/// window is 0.25 × 0.5 with `1152 a.x` and `576 a.y` integers: the table's lines
/// `k/48` and `k/24` are then at `(24k − 1152 a.x)` and `(24k − 576 a.y)` sub-cells from
/// the window's edge, whole numbers, while `a` itself is on no table line. (The integral
/// test below uses the 37 × 23 table.)
#[test]
fn every_window_is_a_verified_warp() {
    let (f, w, h) = aligned_table();
    let t = WindowedDistribution2D::new(&f, w, h).unwrap();
    let window = |ax: f32, ay: f32| {
        (
            Vec2::new(ax / 1152.0, ay / 576.0),
            Vec2::new(ax / 1152.0 + 0.25, ay / 576.0 + 0.5),
        )
    };
    let (cut, zero) = (window(150.0, 50.0), window(200.0, 144.0));
    let windows = [
        ("the whole square", Vec2::ZERO, Vec2::ONE),
        ("cutting cells", cut.0, cut.1),
        (
            "inside one cell",
            Vec2::new(0.401, 0.5),
            Vec2::new(0.403, 0.5004),
        ),
        ("half in the zero band", zero.0, zero.1),
    ];
    // Side by side on rayon, each with its own seed, as one by one.
    use rayon::prelude::*;
    windows
        .into_par_iter()
        .enumerate()
        .for_each(|(k, (name, a, b))| {
            let checks = Checks::default()
                .not_invertible()
                .zero_density_allowed()
                .tests(4);
            common::verify::verify(name, &t.window(a, b), 910 + k as u64, &checks);
        });
}

/// `integral(a, b)` against the sum over cells of weight × overlap area, computed
/// directly, for 1000 random boxes: to 10⁻¹² of the table's total (f64 sums of 851
/// weights, each box a difference of four of them: ~10⁻¹⁵).
#[test]
fn window_integrals_are_the_sums_over_the_cells_they_overlap() {
    let (f, w, h) = table();
    let t = WindowedDistribution2D::new(&f, w, h).unwrap();
    let total: f64 = f.iter().map(|&v| v as f64).sum::<f64>() / (w * h) as f64;
    let mut rng = common::rng(920);
    for _ in 0..1000 {
        let (p, q) = (
            Vec2::new(rng.random(), rng.random()),
            Vec2::new(rng.random(), rng.random()),
        );
        let (a, b) = (p.min(q), p.max(q));
        let overlap = |lo: f32, hi: f32, i: usize, n: usize| {
            ((hi as f64).min((i + 1) as f64 / n as f64) - (lo as f64).max(i as f64 / n as f64))
                .max(0.0)
        };
        let direct: f64 = (0..w * h)
            .map(|k| f[k] as f64 * overlap(a.x, b.x, k % w, w) * overlap(a.y, b.y, k / w, h))
            .sum();
        let got = t.integral(a, b);
        assert!(
            (got - direct).abs() <= 1e-12 * total,
            "[{a}, {b}]: {got} against {direct}"
        );
    }
}

/// A cell-aligned window has the density of a `Distribution2D` built from its cells alone,
/// scaled from that table's unit square to the window: `p(x) = p_sub(x')/area`. On a
/// 64 × 64 grid of points inside the window, to 10⁻⁵ relative (two f32 densities by
/// different arithmetic).
#[test]
fn a_cell_aligned_window_is_the_table_of_its_cells() {
    let (f, w, h) = table();
    let t = WindowedDistribution2D::new(&f, w, h).unwrap();
    let (x0, x1, y0, y1) = (5usize, 30usize, 3usize, 20usize);
    let sub: Vec<f32> = (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .map(|(x, y)| f[y * w + x])
        .collect();
    let d = Distribution2D::new(&sub, x1 - x0, y1 - y0).unwrap();
    let (a, b) = (
        Vec2::new(x0 as f32 / w as f32, y0 as f32 / h as f32),
        Vec2::new(x1 as f32 / w as f32, y1 as f32 / h as f32),
    );
    let area = (b - a).x * (b - a).y;
    for i in 0..64 {
        for j in 0..64 {
            let s = Vec2::new((i as f32 + 0.5) / 64.0, (j as f32 + 0.5) / 64.0);
            let p = a + s * (b - a);
            let (got, want) = (t.pdf(p, a, b), d.pdf(s) / area);
            assert!(
                got.is_finite() && (got - want).abs() <= 1e-5 * want.max(1e-3),
                "{p}: {got} against {want}"
            );
        }
    }
}

/// An 8192 × 4096 sky (the size renderers load), built, and a window of 3 × 2 pixels far
/// into it: its integral against the direct sum of its six cells to 10⁻⁶ relative
/// (the f64 sums it is a difference of are ~3·10⁷ times larger: f32 sums would have
/// cancelled to nothing), and samples inside it with the cells' densities. The table
/// takes 8 bytes per cell of sums (268 MB here) besides the weights.
#[test]
fn an_8k_sky_keeps_a_small_windows_integral() {
    let (w, h) = (8192usize, 4096usize);
    let f: Vec<f32> = (0..w * h)
        .map(|k| 1.0 + ((k * 2_654_435_761) % 1000) as f32 / 100.0)
        .collect();
    let t = WindowedDistribution2D::new(&f, w, h).unwrap();
    let (x0, y0) = (6001usize, 3001usize);
    let (a, b) = (
        Vec2::new(x0 as f32 / w as f32, y0 as f32 / h as f32),
        Vec2::new((x0 + 3) as f32 / w as f32, (y0 + 2) as f32 / h as f32),
    );
    let direct: f64 = (y0..y0 + 2)
        .flat_map(|y| (x0..x0 + 3).map(move |x| (x, y)))
        .map(|(x, y)| f[y * w + x] as f64)
        .sum::<f64>()
        / (w * h) as f64;
    let got = t.integral(a, b);
    assert!((got / direct - 1.0).abs() < 1e-6, "{got} against {direct}");
    assert!(t.bytes() >= 8 * w * h);
    for k in 0..100 {
        let u = Vec2::new((k % 10) as f32 / 10.0 + 0.05, (k / 10) as f32 / 10.0 + 0.05);
        let (p, pdf) = t.sample(u, a, b).expect("the window has density");
        assert!(
            p.cmpge(a).all() && p.cmple(b).all() && pdf == t.pdf(p, a, b) && pdf > 0.0,
            "{p}, {pdf}"
        );
    }
}

/// Bad tables and windows are refused.
#[test]
fn bad_tables_and_windows_are_refused() {
    assert!(WindowedDistribution2D::new(&[1.0, 2.0, 3.0], 2, 2).is_err());
    assert!(WindowedDistribution2D::new(&[], 0, 0).is_err());
    assert!(WindowedDistribution2D::new(&[1.0, -1.0], 2, 1).is_err());
    assert!(WindowedDistribution2D::new(&[1.0, f32::NAN], 2, 1).is_err());
    let t = WindowedDistribution2D::new(&[0.0, 1.0], 2, 1).unwrap();
    // A box where the density is 0, an empty box, a box outside the square: no sample.
    assert!(
        t.sample(Vec2::splat(0.5), Vec2::ZERO, Vec2::new(0.5, 1.0))
            .is_none()
    );
    assert!(
        t.sample(Vec2::splat(0.5), Vec2::splat(0.5), Vec2::splat(0.5))
            .is_none()
    );
    assert!(
        t.sample(Vec2::splat(0.5), Vec2::new(0.5, 0.0), Vec2::new(1.5, 1.0))
            .is_none()
    );
    assert_eq!(
        t.pdf(Vec2::new(0.25, 0.5), Vec2::new(0.5, 0.0), Vec2::ONE),
        0.0
    );
    let _ = t.window(Vec2::ZERO, Vec2::ONE).domain();
}
