//! The bdpt example's tests: bidirectional path tracing and smallpt's estimator against
//! closed forms (the furnace, direct light from a quad and a sphere) and against stored
//! references by other estimators region by region, and the program's plumbing. (The
//! unidirectional estimators are tested by the `pathtracer` example, whose form this
//! example had before.)

use clap::Parser;
use glam::{DVec3, Vec3};
use indicatif::ProgressBar;

use crate::Args;
use crate::common::srgb_byte;
use crate::image_io::{encode, smallpt_byte};
use crate::render::{Film, Summary, render};
use crate::scene::Scene;
use crate::{run, scenes};

/// The seed of every test render: `PATHMATH_TEST_SEED` when set, as in the crate's
/// statistical tests, 11 otherwise.
fn seed() -> u64 {
    std::env::var("PATHMATH_TEST_SEED").ok().and_then(|s| s.trim().parse().ok()).unwrap_or(11)
}

/// Without roulette, paths stop at 20 bounces: in the furnace that truncates
/// `Σ ρᵏ = 2` at `2 (1 − 2⁻²⁰)`, 2e-6 low, inside the f32 slack of its test, and saves
/// two thirds of the time of running all 64.
fn args(scene: &str, strategy: &str, sampler: &str, spp: u32, size: u32, roulette: bool) -> Args {
    let mut v = vec!["pathtracer".to_string(), "--scene".into(), scene.into(), "--strategy".into(), strategy.into(), "--sampler".into(), sampler.into()];
    v.extend(["--spp".into(), spp.to_string(), "--width".into(), size.to_string(), "--height".into(), size.to_string(), "--seed".into(), seed().to_string()]);
    if !roulette {
        v.extend(["--no-roulette".into(), "--max-depth".into(), "20".into()]);
    }
    Args::parse_from(v)
}

fn render_quiet(a: &Args, threads: usize) -> (Scene, Vec<Vec3>, Summary) {
    let mut scene = scenes::build(a.scene_name(), Some((a.width.unwrap(), a.height.unwrap())), a.albedo).unwrap();
    crate::apply_lens(&mut scene, a).unwrap();
    let (image, summary) = render(&scene, &a.settings(), threads, &ProgressBar::hidden());
    (scene, image, summary)
}

/// The furnace: every pixel's expectation is 1/(1 − ρ) = 2 for smallpt's estimator (the
/// `pathtracer` example's tests hold its own estimators to the same), with and without
/// roulette, independent and Sobol samples.
///
/// The whole image's mean (24² pixels × 512 paths) is compared at 5 standard errors
/// ≤ 0.5 % (asserted; the per-path standard errors overstate the QMC samplers' error, so
/// for them the check is conservative). Each pixel of a 4 × 4 render at 1024 spp is
/// compared with its own standard error. All 4 + 64 comparisons at a family-wise 1 %
/// (Šidák, |z| ≤ 4.4), plus the f32 rounding that zero-variance estimators show (BSDF
/// sampling without roulette returns 2 up to a few ulps of each of ~20 terms: ≲ 1e-5 of
/// 2; `args` says why it stops at 20). Why 1024 per pixel: with roulette a path's value is nearly two-valued (it
/// survives with q ≈ 1/8 or not), and at 64 samples a pixel with one or no survivor has a
/// small mean *and* a small sample variance — a 0.2 % event per pixel that no z-test
/// survives; at 1024 the survivor count is ~128 ± 11 and the mean is close to normal.
#[test]
fn furnace_is_two_for_every_strategy_and_sampler() {
    let z_max = z_critical(4 + 4 * 16);
    let truth = crate::reference::furnace(0.5);
    for strategy in ["smallpt"] {
        for sampler in ["independent", "sobol"] {
            for roulette in [true, false] {
                let what = format!("{strategy}, {sampler}, roulette {roulette}");
                let a = args("furnace", strategy, sampler, 512, 24, roulette);
                let (_, image, summary) = render_quiet(&a, 2);
                assert_eq!(summary.non_finite, 0);
                assert!(image.iter().all(|c| c.is_finite()));
                let (mean, se) = region(&summary, 24, 0..24, 0..24);
                assert!(5.0 * se <= 0.005 * truth, "{what}: standard error {se} is too large to see a 0.5 % bias");
                assert!(mean.is_finite() && (mean - truth).abs() <= z_max * se + 1e-5, "{what}: mean {mean} ± {se}");
                let a = args("furnace", strategy, sampler, 1024, 4, roulette);
                let (_, image, summary) = render_quiet(&a, 2);
                for (k, p) in summary.pixels.iter().enumerate() {
                    let err = (p.mean() - truth).abs();
                    assert!(image[k].is_finite() && err <= z_max * p.standard_error() + 1e-5, "{what}, pixel {k}: {} ± {}", p.mean(), p.standard_error());
                }
            }
        }
    }
}

/// `--max-depth D` means at most D bounces for every estimator (pbrt's `maxDepth`): in the
/// furnace without roulette the image is then exactly the partial sum Σ_{k ≤ D} ρ^k —
/// 1 (emission only), 1.5 (direct light), 1.875 — whichever strategy found the light.
/// Before, `radiance` stopped BSDF paths one bounce short of light sampling's (1.75
/// against 1.875 at D = 3, a 6.7 % difference), and smallpt's estimator counted as this
/// test does. Whole-image means of 16² pixels × 1024 paths, each against its partial sum at
/// 5 standard errors ≤ 0.5 % of it (asserted), within a family-wise 1 % over the 3
/// comparisons (Šidák, |z| ≤ 3.2; BSDF sampling is zero-variance here, so its tolerance
/// is the f32 rounding of a few terms, 1e-5).
#[test]
fn max_depth_bounds_the_bounces_of_every_estimator() {
    let z_max = z_critical(3);
    for (depth, truth) in [(0u32, 1.0f64), (1, 1.5), (3, 1.875)] {
        for strategy in ["smallpt"] {
            let mut a = args("furnace", strategy, "independent", 1024, 16, false);
            a.max_depth = depth;
            let (_, image, summary) = render_quiet(&a, 2);
            assert!(summary.non_finite == 0 && image.iter().all(|c| c.is_finite()));
            let (mean, se) = region(&summary, 16, 0..16, 0..16);
            assert!(5.0 * se <= 0.005 * truth, "{strategy}, depth {depth}: standard error {se} cannot see a 0.5 % error");
            assert!(mean.is_finite() && (mean - truth).abs() <= z_max * se + 1e-5, "{strategy}, max depth {depth}: mean {mean} ± {se}, expected {truth}");
        }
    }
}

/// Renders `scene` at `w × h` with the independent sampler (whose per-pixel standard
/// errors are honest), unclamped, with the render seed `render_seed` (see
/// [`render_seed`]); returns the image's statistics.
fn independent_render(scene: &str, estimator: &str, size: (u32, u32), spp: u32, render_seed: u64) -> Summary {
    let (_, image, summary) = render_quiet(&unclamped_args(scene, estimator, "independent", size, spp, render_seed, &[]), 2);
    assert!(image.iter().all(|c| c.is_finite()) && summary.non_finite == 0, "{scene}, {estimator}: non-finite pixels");
    summary
}

/// The arguments of an unclamped render of `scene` by `estimator` with `sampler`, `extra`
/// appended.
fn unclamped_args(scene: &str, estimator: &str, sampler: &str, (w, h): (u32, u32), spp: u32, render_seed: u64, extra: &[&str]) -> Args {
    let mut v: Vec<String> = ["pathtracer", "--scene", scene, "--strategy", estimator, "--sampler", sampler, "--no-clamp"].iter().map(|s| s.to_string()).collect();
    v.extend(["--spp".into(), spp.to_string(), "--width".into(), w.to_string(), "--height".into(), h.to_string(), "--seed".into(), render_seed.to_string()]);
    v.extend(extra.iter().map(|s| s.to_string()));
    Args::parse_from(v)
}

/// The render seed of `stream` (< 10⁶) under the test seed: distinct for every stream and
/// test seed, so that renders compared with each other, and the same render under two
/// test seeds of a sweep, are independent.
fn render_seed(stream: u64) -> u64 {
    seed() * 1_000_000 + stream
}

/// A region's mean over its pixels and the standard error of that mean (from each pixel's
/// paths: the pixels are independent).
fn region(summary: &Summary, w: u32, xs: std::ops::Range<u32>, ys: std::ops::Range<u32>) -> (f64, f64) {
    let (mut sum, mut var, mut n) = (0.0, 0.0, 0.0);
    for y in ys {
        for x in xs.clone() {
            let p = &summary.pixels[(y * w + x) as usize];
            sum += p.mean();
            var += p.standard_error().powi(2);
            n += 1.0;
        }
    }
    (sum / n, var.sqrt() / n)
}

/// One comparison of two estimates: the z-score of their difference, and the standard
/// error of the difference relative to the reference (the test's resolution).
struct Comparison {
    what: String,
    z: f64,
    relative_se: f64,
    difference: f64,
    /// Degrees of freedom of the standard error when it comes from batch means (Student
    /// t), `None` when from per-path variances over many paths (normal).
    dof: Option<f64>,
}

/// The two-sided critical value of `z` for `tests` comparisons at a family-wise level of
/// 1 % (Šidák: each at `1 − 0.99^(1/tests)`), from the normal distribution.
fn z_critical(tests: usize) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal};
    let alpha = 1.0 - 0.99f64.powf(1.0 / tests as f64);
    Normal::new(0.0, 1.0).unwrap().inverse_cdf(1.0 - alpha / 2.0)
}

/// The same from Student's t with `dof` degrees of freedom.
fn t_critical(tests: usize, dof: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    let alpha = 1.0 - 0.99f64.powf(1.0 / tests as f64);
    StudentsT::new(0.0, 1.0, dof).unwrap().inverse_cdf(1.0 - alpha / 2.0)
}

/// Checks comparisons at a family-wise level of 1 %, after checking that each has the
/// resolution it is meant to have: its standard error must be at most `resolution` / 5
/// of the reference (a difference of `resolution` is then 5 standard errors). A test
/// whose noise hides the bias it is for fails here instead of passing.
fn assert_agree(comparisons: &[(Comparison, f64)], family: usize) {
    let critical = |c: &Comparison| c.dof.map_or_else(|| z_critical(family), |dof| t_critical(family, dof));
    // For the log: how close the worst comparison came to each limit.
    let worst = |f: &dyn Fn(&(Comparison, f64)) -> f64| comparisons.iter().max_by(|a, b| f(a).total_cmp(&f(b))).map(|c| (f(c), c.0.what.clone()));
    if let Some((r, what)) = worst(&|(c, res)| c.relative_se / (res / 5.0)) {
        println!("largest standard error: {:.2} of the allowed, {what}", r);
    }
    if let Some((r, what)) = worst(&|(c, _)| c.z.abs() / critical(c)) {
        println!("largest |z|: {:.2} of the allowed, {what}", r);
    }
    for (c, resolution) in comparisons {
        let z_max = critical(c);
        assert!(c.z.is_finite() && c.relative_se.is_finite(), "{}: not finite", c.what);
        assert!(c.relative_se <= resolution / 5.0, "{}: the standard error {:.3} % is above {:.3} %: this comparison could not see a {:.1} % bias", c.what, 100.0 * c.relative_se, 100.0 * resolution / 5.0, 100.0 * resolution);
        assert!(c.z.abs() <= z_max, "{}: {:+.3} % = {:+.2} standard errors (family-wise 1 % allows {z_max:.2})", c.what, 100.0 * c.difference, c.z);
    }
}

/// A stored reference: the region table of a long render by another estimator (written
/// by [`write_region_reference`]), `(k, rx, ry, mean, se)` per line.
fn stored_regions(text: &str) -> Vec<(u32, u32, u32, f64, f64)> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            (f[0].parse().unwrap(), f[1].parse().unwrap(), f[2].parse().unwrap(), f[3].parse().unwrap(), f[4].parse().unwrap())
        })
        .collect()
}

/// A region's mean over independent `batches` and its standard error from their spread
/// (`batches.len() − 1` degrees of freedom).
fn batch_mean(batches: &[Summary], w: u32, xs: std::ops::Range<u32>, ys: std::ops::Range<u32>) -> (f64, f64) {
    let means: Vec<f64> = batches.iter().map(|s| region(s, w, xs.clone(), ys.clone()).0).collect();
    let k = means.len() as f64;
    let m = means.iter().sum::<f64>() / k;
    (m, (means.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (k - 1.0) / k).sqrt())
}

/// Compares `batches` of a render with a stored reference: over the whole image at
/// `resolution` (relative), over 2 × 2 regions at twice that (relative to each region's
/// mean), and over 4 × 4 regions at four times that, relative to the region's mean or the
/// image's, whichever is larger (a dark corner would otherwise need several times the
/// paths of the rest; a bias there of that size relative to the image is still caught).
fn compare_with_stored(what: &str, batches: &[Summary], (w, h): (u32, u32), table: &[(u32, u32, u32, f64, f64)], resolution: f64) -> Vec<(Comparison, f64)> {
    assert_eq!(table.len(), 1 + 4 + 16, "{what}: the stored reference has the wrong number of regions");
    let image_mean = table[0].3;
    let k_b = batches.len() as f64;
    table
        .iter()
        .map(|&(k, rx, ry, mb, sb)| {
            let (ma, sa) = batch_mean(batches, w, rx * w / k..(rx + 1) * w / k, ry * h / k..(ry + 1) * h / k);
            let se = (sa * sa + sb * sb).sqrt();
            let scale = if k == 4 { mb.max(image_mean) } else { mb };
            let c = Comparison {
                what: format!("{what}, {k}×{k} region ({rx}, {ry}): {ma:.5} ± {sa:.5} vs {mb:.5} ± {sb:.5}"),
                z: (ma - mb) / se,
                relative_se: se / scale,
                difference: (ma - mb) / scale,
                // The reference's standard error (10⁹ paths, a few times smaller than the
                // batches') is treated as known: t with the batches' dof is conservative.
                dof: Some(k_b - 1.0),
            };
            (c, resolution * k as f64)
        })
        .collect()
}

/// Renders `batches` independent images of `scene` by bidirectional path tracing (`extra`
/// arguments appended) and returns each as a [`Summary`] whose pixels hold the image's
/// values — light tracing's splats included, which the per-pixel path statistics of a
/// bidirectional render leave out — for the batch-means comparisons.
fn bdpt_batches(scene: &str, sampler: &str, (w, h): (u32, u32), spp: u32, batches: u32, stream: u64, extra: &[&str]) -> Vec<Summary> {
    (0..batches)
        .map(|b| {
            let (_, image, summary) = render_quiet(&unclamped_args(scene, "bdpt", sampler, (w, h), spp, render_seed(1000 * stream + b as u64), extra), 2);
            assert!(image.iter().all(|c| c.is_finite() && c.min_element() >= 0.0) && summary.non_finite == 0, "{scene}: non-finite or negative pixels");
            let pixels = image
                .iter()
                .map(|c| {
                    let mut st = pathmath::estimate::RunningStats::new();
                    st.push(((c.x + c.y + c.z) / 3.0) as f64);
                    st
                })
                .collect();
            Summary { pixels, ..Summary::default() }
        })
        .collect()
}

/// Bidirectional path tracing against the closed forms: the furnace (2 in every pixel,
/// with roulette; and 1.875 = Σ_{k ≤ 3} ½ᵏ at `--max-depth 3` without: every strategy
/// of a path counts its bounces alike), and direct light from a two-sided quad and from a
/// sphere (`reference::expected`), with the independent sampler and with Sobol.
/// Standard errors from the spread of 16 independent renders' means (Student t, 15 dof):
/// the per-pixel path statistics leave light tracing's splats out.
///
/// Resolution (asserted): 5 standard errors ≤ 0.5 % for each image mean and ≤ 2 % of
/// the image's mean for each of 4 × 4 regions of the direct scenes; all at a family-wise
/// 1 % (Šidák over the comparisons). What it catches: splats divided by the wrong number
/// of light paths or with the wrong importance — a wrong scale moves an image by light
/// tracing's share of it: splats × 1.1 move direct-quad's mean by +0.31 % (21 standard
/// errors; checked, it fails), the furnace's only by 0.003 % (light tracing carries almost
/// none of its weight: 256 pixels see the whole sphere); a sphere light that emits from
/// the wrong face (the furnace's is seen from inside); weights that do not sum to 1 for
/// some path length; a lost `max_depth` bound.
#[test]
fn bdpt_matches_the_closed_forms() {
    let mut all = Vec::new();
    let cases: [(&str, (u32, u32), u32, &[&str], f64); 4] = [
        ("furnace", (16, 16), 32, &[], 0.0),
        ("furnace", (16, 16), 32, &["--no-roulette", "--max-depth", "3"], 1.875),
        ("direct-quad", (32, 32), 64, &[], 0.0),
        ("direct-sphere", (32, 32), 64, &[], 0.0),
    ];
    for (stream, &(scene_name, (w, h), spp, extra, partial)) in cases.iter().enumerate() {
        for (j, sampler) in ["independent", "sobol"].into_iter().enumerate() {
            let batches = bdpt_batches(scene_name, sampler, (w, h), spp, 16, 10 * stream as u64 + j as u64, extra);
            let scene = scenes::build(scene_name, Some((w, h)), 0.5).unwrap();
            let mut expected = crate::reference::expected(scene_name, &scene, 0.5).unwrap();
            if partial > 0.0 {
                expected.iter_mut().for_each(|e| *e = partial);
            }
            let truth = expected.iter().sum::<f64>() / expected.len() as f64;
            let k = if scene_name == "furnace" { 1 } else { 4 };
            let regions = (0..k * k).map(|r| (r % k, r / k, k)).chain(std::iter::once((0, 0, 1)));
            for (rx, ry, k) in regions {
                let (xs, ys) = (rx * w / k..(rx + 1) * w / k, ry * h / k..(ry + 1) * h / k);
                let exact = ys.clone().flat_map(|y| xs.clone().map(move |x| (y * w + x) as usize)).map(|i| expected[i]).sum::<f64>() / (xs.len() * ys.len()) as f64;
                let (m, se) = batch_mean(&batches, w, xs, ys);
                let c = Comparison {
                    what: format!("bdpt, {scene_name} {extra:?}, {sampler}, {k}×{k} region ({rx}, {ry}): {m:.5} ± {se:.5} vs closed form {exact:.5}"),
                    z: (m - exact) / se,
                    relative_se: se / truth,
                    difference: (m - exact) / truth,
                    dof: Some(batches.len() as f64 - 1.0),
                };
                all.push((c, if k == 1 { 0.005 } else { 0.02 }));
            }
        }
    }
    let family = all.len();
    assert_agree(&all, family);
}

/// Bidirectional path tracing converges to the stored references of other estimators,
/// region by region (as `cornell_box_agrees_with_bsdf_sampling_region_by_region` and
/// `smallpt_scene_agrees_with_smallpts_estimator_region_by_region` hold MIS to them): the
/// Cornell box against 10⁹ BSDF-sampled paths, smallpt's scene against 6·10⁸ paths of
/// smallpt's own estimator. Resolution (asserted): 5 standard errors ≤ 1 % over the
/// image, ≤ 2 % in each of 2 × 2 regions, ≤ 4 % of the image's mean (or the region's)
/// in each of 4 × 4 (`compare_with_stored`); standard errors from 16 independent renders
/// (t, 15 dof). What it catches that the closed forms cannot: a wrong density through a
/// delta vertex (both scenes have a mirror and a glass sphere, whose caustics only the
/// strategies `s = 0` and `t = 1` find), a shadow ray between subpaths that lets light
/// through, smallpt's tent filter in the splats. Samples: 768 and 512 per pixel in
/// each of the 16 renders; at 256 for smallpt's scene, the 4 × 4 region holding most of
/// the mirror sphere came out at 0.82–1.03 of its allowed standard error over 7 seeds
/// (16 batch means of a heavy-tailed region estimate their own spread loosely), and
/// failed the resolution check once. Densities through a delta vertex left
/// as the 0 they are stored as, instead of cancelling: +8.7 % over the Cornell box (89
/// standard errors; checked).
#[test]
fn bdpt_agrees_with_other_estimators_region_by_region() {
    let mut all = Vec::new();
    let cornell = stored_regions(include_str!("references/cornell-32x32-bsdf.txt"));
    all.extend(compare_with_stored("cornell, bdpt vs the reference", &bdpt_batches("cornell", "independent", (32, 32), 768, 16, 100, &[]), (32, 32), &cornell, 0.01));
    let smallpt = stored_regions(include_str!("references/smallpt-32x24-smallpt.txt"));
    all.extend(compare_with_stored("smallpt, bdpt vs the reference", &bdpt_batches("smallpt", "independent", (32, 24), 512, 16, 101, &[]), (32, 24), &smallpt, 0.01));
    let family = all.len();
    assert_agree(&all, family);
}

#[test]
fn the_image_does_not_depend_on_the_thread_count() {
    // Light tracing adds to other tiles' pixels from every thread: the splats' exact sums
    // keep the image the same.
    for scene in ["cornell", "smallpt"] {
        let mut a = args(scene, "bdpt", "sobol", 4, 20, true);
        a.no_clamp = true;
        let (_, one, _) = render_quiet(&a, 1);
        let (_, three, _) = render_quiet(&a, 3);
        assert!(one == three, "bdpt, {scene}: images differ between 1 and 3 threads");
    }
}

#[test]
fn every_scene_renders_under_every_strategy_and_sampler_without_nan() {
    for scene in ["cornell", "cornell-gold", "veach", "smallpt", "furnace", "direct-quad", "direct-sphere"] {
        for strategy in ["smallpt", "bdpt"] {
            for sampler in ["independent", "stratified", "halton", "sobol"] {
                let mut a = args(scene, strategy, sampler, 4, 8, true);
                a.no_clamp = strategy == "bdpt";
                let (_, image, summary) = render_quiet(&a, 2);
                assert!(image.iter().all(|c| c.is_finite() && c.min_element() >= 0.0), "{scene}, {strategy}, {sampler}");
                assert_eq!(summary.non_finite, 0, "{scene}, {strategy}, {sampler}");
            }
        }
    }
}

#[test]
fn smallpt_camera_is_smallpts() {
    // The centre of the image plane is smallpt's view direction.
    let (w, h) = (1024.0, 768.0);
    let d = scenes::smallpt_direction(w / 2.0 - 0.5, h / 2.0 - 0.5, 0.5, 0.5, 1.0, 1.0, w, h);
    let dir = DVec3::new(0.0, -0.042612, -1.0).normalize();
    assert!((d - dir).length() < 1e-12, "{d}");
    // The tent filter spans one subpixel each side: r = 0 → −1, r → 2 → +1.
    let a = scenes::smallpt_direction(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, w, h);
    let b = scenes::smallpt_direction(0.0, 0.0, 0.0, 0.0, 2.0, 2.0, w, h);
    let cx = DVec3::new(w * 0.5135 / h, 0.0, 0.0);
    assert!(((b - a).x - cx.x / w).abs() < 1e-12);
    // What g++'s smallpt computes: the ray starts 140 along the *normalised* direction
    // (`d.norm()` is evaluated first and normalises d in place; see `smallpt_ray`).
    let ray = scenes::smallpt_ray((3, 100), (1.0, 0.0), glam::Vec2::new(0.2, 0.9), (256.0, 192.0));
    let eye = Vec3::new(50.0, 52.0, 295.6);
    assert!(((ray.origin - eye).length() - 140.0).abs() < 1e-3, "{}", (ray.origin - eye).length());
    assert!((ray.origin - eye).normalize().dot(ray.direction) > 1.0 - 1e-6);
    assert_eq!(smallpt_byte(1.0), 255);
    assert_eq!(smallpt_byte(0.0), 0);
    assert_eq!(smallpt_byte(0.5), (255.0 * 0.5f32.powf(1.0 / 2.2) + 0.5) as u8);
}

#[test]
fn bad_arguments_are_refused_and_outputs_encode() {
    let parse = |v: &[&str]| Args::try_parse_from(std::iter::once("pathtracer").chain(v.iter().copied()));
    for bad in [&["--spp", "0"][..], &["--scene", "nowhere"], &["--width", "0"], &["--spp", "many"], &["--strategy", "magic"], &["--bogus"], &["--max-depth", "4097"]] {
        assert!(parse(bad).is_err(), "{bad:?} was accepted");
    }
    assert!(parse(&["--max-depth", "4096"]).is_ok());
    let a = parse(&["--out", "/nonexistent-dir/x.png", "--spp", "1", "--width", "4", "--height", "4"]).unwrap();
    assert!(run(&a).is_err(), "an unwritable output must be refused");
    let a = parse(&["--out", "x.tiff"]).unwrap();
    assert!(run(&a).is_err(), "an unknown extension must be refused");
    let a = parse(&["--scene", "furnace", "--albedo", "1.0"]).unwrap();
    assert!(run(&a).is_err());
    let a = parse(&["--scene", "smallpt", "--spp", "6", "--width", "4", "--height", "4"]).unwrap();
    assert!(run(&a).unwrap_err().contains("multiple of 4"));
    // Bidirectional path tracing joins light paths to a pinhole, and adds them to pixels
    // after smallpt's clamp could see them.
    let a = parse(&["--strategy", "bdpt", "--aperture", "0.1", "--spp", "1", "--width", "4", "--height", "4", "--out", "/tmp/pathtracer-unused.pfm"]).unwrap();
    assert!(run(&a).unwrap_err().contains("pinhole"));
    let a = parse(&["--scene", "smallpt", "--strategy", "bdpt", "--spp", "4", "--width", "4", "--height", "4", "--out", "/tmp/pathtracer-unused.pfm"]).unwrap();
    assert!(run(&a).unwrap_err().contains("--no-clamp"));
    let a = parse(&["--strategy", "bdpt", "--max-depth", "257", "--spp", "1", "--width", "4", "--height", "4", "--out", "/tmp/pathtracer-unused.pfm"]).unwrap();
    assert!(run(&a).unwrap_err().contains("--max-depth up to 256"));
    let a = parse(&["--reference", "/nonexistent-dir/r.pfm", "--spp", "1", "--width", "4", "--height", "4", "--out", "/tmp/pathtracer-unused.pfm"]).unwrap();
    assert!(run(&a).unwrap_err().contains("cannot read the reference"));
    // PFM: header and 3 floats per pixel.
    let img = vec![Vec3::new(1.0, 2.0, 3.0); 6];
    let pfm = encode(std::path::Path::new("a.pfm"), &img, 3, 2, Film::Camera).unwrap();
    assert!(pfm.starts_with(b"PF\n3 2\n-1.0\n") && pfm.len() == 12 + 6 * 12);
    assert!(encode(std::path::Path::new("a.exr"), &img, 3, 2, Film::Camera).unwrap().starts_with(&[0x76, 0x2f, 0x31, 0x01]));
    assert_eq!(srgb_byte(1.0), 255);
    assert_eq!(srgb_byte(0.0), 0);
}

/// Writes the region table of a long render: `k rx ry mean se` for the whole image
/// (k = 1) and the k × k regions, k = 2, 4. Run by hand to make a stored reference:
/// `PATHTRACER_REFERENCE=cornell,bsdf,32,32,1048576 cargo test --release --example
/// pathtracer -- --ignored write_region_reference --nocapture > file`.
#[test]
#[ignore]
fn write_region_reference() {
    let spec = std::env::var("PATHTRACER_REFERENCE").expect("PATHTRACER_REFERENCE=scene,estimator,w,h,spp");
    let f: Vec<&str> = spec.split(',').collect();
    let (w, h, spp): (u32, u32, u32) = (f[2].parse().unwrap(), f[3].parse().unwrap(), f[4].parse().unwrap());
    // The stored tables' headers give the render seed: seed() · 1000 + 999.
    let s = independent_render(f[0], f[1], (w, h), spp, seed() * 1000 + 999);
    println!("# {} {w}x{h}, --strategy {} --sampler independent --no-clamp, {spp} spp, seed {}: k rx ry mean se", f[0], f[1], seed() * 1000 + 999);
    for k in [1u32, 2, 4] {
        for ry in 0..k {
            for rx in 0..k {
                let (m, se) = region(&s, w, rx * w / k..(rx + 1) * w / k, ry * h / k..(ry + 1) * h / k);
                println!("{k} {rx} {ry} {m:.9} {se:.9}");
            }
        }
    }
}
