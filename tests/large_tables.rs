//! Tables at the sizes renderers load: an 8192 × 4096 and a 16384 × 8192 sky build,
//! stay within their stated bytes per pixel (measured by a counting allocator, so a
//! temporary copy of the luminance would show), normalise, and sample with densities
//! that agree with `pdf`; an 8K map passes every check of the harness. And the limits
//! per side are errors, not silent repeats.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::f64::consts::PI;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::{Vec2, Vec3};
use pathmath::sampling::{
    CompactDistribution2D, Distribution2D, DistributionError, Domain, EnvironmentMap,
    EqualAreaEnvironmentMap, Hierarchical2D, MAX_SIDE, Warp,
};
use rand::RngExt;

/// The system allocator, counting the bytes live and their peak since the last reset.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The tests share the counters: one at a time.
static SERIAL: Mutex<()> = Mutex::new(());

/// The peak of live bytes above those live before, while `f` runs, and its result.
fn peak_during<T>(f: impl FnOnce() -> T) -> (usize, T) {
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let out = f();
    (PEAK.load(Ordering::Relaxed) - before, out)
}

/// A sky: brighter towards the zenith, a dark ground, and a sun 10⁴ times the sky.
fn sky(w: usize, h: usize) -> Vec<f32> {
    let mut out = vec![0.0f32; w * h];
    for (y, row) in out.chunks_exact_mut(w).enumerate() {
        let theta = PI as f32 * (y as f32 + 0.5) / h as f32;
        let base = if theta < std::f32::consts::FRAC_PI_2 {
            0.2 + theta.cos()
        } else {
            0.05
        };
        for (x, v) in row.iter_mut().enumerate() {
            let phi = std::f32::consts::TAU * (x as f32 + 0.5) / w as f32;
            let near_sun = (theta - 1.0).powi(2) + (phi - 2.0).powi(2) < 0.0004;
            *v = if near_sun { base + 1e4 } else { base };
        }
    }
    out
}

/// Builds the map of a `w × h` sky and checks: the peak allocation of the build is at
/// most 4.30 bytes per pixel (the table's 4, its rows' indexes 4/16 + 4/256, and its
/// rows' heights and marginal: 4 + 20
/// bytes per row, 0.002 per pixel at h = w/2 ≥ 4096); ∫ p dω = Σ p ΔΩ over every pixel is
/// 1 (the densities are exactly the table's fixed-point probabilities, each an f64
/// product rounded to f32: 6·10⁻⁸ relative, which over 10⁸ pixels of one sign sums to
/// at most that: 10⁻⁶ allowed); and 10⁵ samples each land where their pdf says, with a
/// finite, positive density that `pdf` repeats exactly.
fn check_map(w: usize, h: usize) -> EnvironmentMap {
    let l = sky(w, h);
    let (peak, map) =
        peak_during(|| EnvironmentMap::new(&l, w, h).expect("a production-size sky builds"));
    let per_pixel = peak as f64 / (w * h) as f64;
    println!(
        "{w} × {h}: peak {:.3} bytes per pixel during the build; the map holds {:.3}",
        per_pixel,
        map.bytes() as f64 / (w * h) as f64
    );
    assert!(
        per_pixel <= 4.30,
        "{w} × {h}: the build allocated {per_pixel:.3} bytes per pixel"
    );

    let mut integral = 0.0f64;
    for y in 0..h {
        let solid = map.pixel_solid_angle(y);
        integral += (0..w).map(|x| map.pixel_pdf(x, y) as f64).sum::<f64>() * solid;
    }
    assert!(
        integral.is_finite() && (integral - 1.0).abs() < 1e-6,
        "{w} × {h}: ∫ p dω = {integral}"
    );
    // `pixel_pdf` is what `pdf` gives the pixel's directions: at its centre, for a row.
    let y = h / 3;
    let theta = PI * (y as f64 + 0.5) / h as f64;
    for x in (0..w).step_by(97) {
        let phi = 2.0 * PI * (x as f64 + 0.5) / w as f64;
        let d = Vec3::new(
            (theta.sin() * phi.cos()) as f32,
            (theta.sin() * phi.sin()) as f32,
            theta.cos() as f32,
        );
        assert_eq!(map.pdf(d), map.pixel_pdf(x, y), "pixel ({x}, {y})");
    }

    // Each row's weight (L Δz summed), for the shares the fixed point's bound needs.
    let rows: Vec<f64> = (0..h)
        .map(|y| {
            l[y * w..(y + 1) * w].iter().map(|&v| v as f64).sum::<f64>() * map.pixel_solid_angle(y)
        })
        .collect();
    let all: f64 = rows.iter().sum();
    let unit = u32::MAX as f64;
    let mut rng = common::rng(0x5e7);
    for _ in 0..100_000 {
        let u = Vec2::new(rng.random(), rng.random());
        let (d, pdf) = map.sample_with_pdf(u);
        assert!(d.is_finite() && (d.length() - 1.0).abs() < 1e-6, "{u}: {d}");
        assert!(
            pdf.is_finite() && pdf > 0.0 && map.pdf(d) == pdf,
            "{u}: {pdf} vs {}",
            map.pdf(d)
        );
        let (x, y) = map.pixel(d);
        let expected = l[y * w + x] as f64 / map.integral();
        // The fixed point (`CompactDistribution2D`): the row, of share s_r, and the pixel
        // in it, of share s_p, are each off by one unit of U = 2³² − 1 and what the bins
        // lifted to 257 units took (at most 257 per bin: w + h bins): ≤ 1/(U s_r) +
        // 1/(U s_p) + 257 (w + h)/U; and the f32 rounding of the density, 6·10⁻⁸.
        let s_row = rows[y] / all;
        let s_pixel = l[y * w + x] as f64 * map.pixel_solid_angle(y) / rows[y];
        let allowed =
            1.0 / (unit * s_row) + 1.0 / (unit * s_pixel) + 257.0 * (w + h) as f64 / unit + 1e-7;
        assert!(
            ((pdf as f64) - expected).abs() <= allowed * expected,
            "{u}: {pdf} vs {expected} (allowed {allowed:.1e})"
        );
    }
    map
}

/// An 8K sky: builds, stays within its bytes, normalises, samples.
#[test]
fn an_8k_sky_builds_and_samples_within_its_bytes() {
    let _one = SERIAL.lock().unwrap();
    check_map(8192, 4096);
}

/// An 8K and a 16K map of a sky whose luminance is constant on blocks of 16 × 16 (32 ×
/// 32) pixels, as the harness sees them: declared on the lat-long chart of the blocks
/// (512 × 256), which is exact for them because their density is constant on each block
/// (each pixel's density is L/Φ up to the fixed point's 10⁻⁶ here) — on the chart of
/// their own 33 M and 134 M pixels the harness's quadrature would take hours. Every
/// check: χ² at 10⁶ samples (Šidák over the two), the normalisation, the Jacobian against
/// the pdf, and the inverse, through all the cells of the tables. About a minute and a
/// half: `cargo test --release --test large_tables -- --ignored`.
#[test]
#[ignore]
fn production_size_maps_pass_every_check() {
    let _one = SERIAL.lock().unwrap();
    struct Blocks(EnvironmentMap);
    impl Warp for Blocks {
        type Point = Vec3;
        fn sample(&self, u: Vec2) -> Vec3 {
            self.0.sample(u)
        }
        fn sample_with_pdf(&self, u: Vec2) -> (Vec3, f32) {
            self.0.sample_with_pdf(u)
        }
        fn pdf(&self, w: Vec3) -> f32 {
            self.0.pdf(w)
        }
        fn invert(&self, w: Vec3) -> Option<Vec2> {
            self.0.invert(w)
        }
        fn domain(&self) -> Domain {
            Domain::LatLong {
                width: 512,
                height: 256,
            }
        }
    }
    let coarse = sky(512, 256);
    for (k, block) in [16usize, 32].into_iter().enumerate() {
        let (w, h) = (512 * block, 256 * block);
        let fine: Vec<f32> = (0..w * h)
            .map(|i| coarse[(i / w / block) * 512 + (i % w) / block])
            .collect();
        let map = Blocks(EnvironmentMap::new(&fine, w, h).unwrap());
        drop(fine);
        common::verify::verify(
            &format!("{w} × {h} sky of {block} × {block} blocks"),
            &map,
            0x8c + k as u64,
            &common::verify::checks(2),
        );
    }
}

/// A 16K sky (134 M pixels, 537 MB of luminance), as above.
#[test]
fn a_16k_sky_builds_and_samples_within_its_bytes() {
    let _one = SERIAL.lock().unwrap();
    check_map(16384, 8192);
}

/// The limits are per side, and clear: a side of 2²³ + 1 is refused before anything is
/// allocated; 2²³ cells in a row are taken, each reachable. The square maps share the
/// limit.
#[test]
fn the_limits_are_per_side_and_clear() {
    let _one = SERIAL.lock().unwrap();
    let too_long = MAX_SIDE + 1;
    let (peak, r) = peak_during(|| CompactDistribution2D::from_fn(too_long, 1, |_, _| 1.0));
    assert_eq!(r, Err(DistributionError::TooLarge(too_long)));
    assert!(peak < 1 << 20, "the refusal allocated {peak} bytes");
    assert_eq!(
        Hierarchical2D::from_fn(1, too_long, |_, _| 1.0).unwrap_err(),
        DistributionError::TooLarge(too_long)
    );
    // The longest row: 2²³ cells of weights 1 and 3, densities ½ and 3/2. A 1-cell's
    // share, 2⁻²⁴, is 256 units of U: lifted to the floor of 257 (+0.4 %), which the
    // 3-cells pay (−0.1 %): 1 % allowed.
    let row =
        CompactDistribution2D::from_fn(MAX_SIDE, 1, |x, _| if x % 2 == 0 { 1.0 } else { 3.0 })
            .unwrap();
    let (p, pdf) = row.sample_with_pdf(Vec2::new(0.5, 0.5));
    let want = if ((p.x as f64 * MAX_SIDE as f64) as usize).is_multiple_of(2) {
        0.5
    } else {
        1.5
    };
    assert!(
        (0.0..=1.0).contains(&p.x) && (pdf - want).abs() < 1e-2 * want,
        "{pdf} vs {want}"
    );
    // 2-D tables are limited per side only: a 2¹³ × 2¹² table (2²⁵ cells, twice the old
    // limit on the total) builds.
    let n = (1usize << 13, 1usize << 12);
    assert!(Distribution2D::new(&vec![1.0; n.0 * n.1], n.0, n.1).is_ok());
    assert!(EqualAreaEnvironmentMap::new(&vec![1.0; 4096 * 4096], 4096).is_ok());
}
