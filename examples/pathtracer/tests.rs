//! The path tracer's tests: estimators against closed forms (the furnace, direct light
//! from a quad and a sphere) and against other estimators region by region (the Cornell
//! box and its gold sphere against BSDF sampling; smallpt's scene against smallpt's own
//! estimator), and the program's plumbing.

use clap::Parser;
use glam::{DVec3, Vec2, Vec3};
use indicatif::ProgressBar;

use crate::Args;
use crate::film::{Film, render};
use crate::image_io::{encode_image, srgb_byte};
use crate::integrator::{Integrator, PathTracer, Strategy, radiance};
use crate::scenes::Scene;
use crate::{run, scenes};
use pathmath::testing::{IntegratorChecks, analytic_scenes, verify_integrator_on};

#[path = "../render/agree.rs"]
mod agree;
#[path = "../render/reference.rs"]
mod reference;
use agree::*;

/// The arguments of a `size × size` render; without roulette, paths stop at 20 bounces:
/// in the furnace that truncates `Σ ρᵏ = 2` at `2 (1 − 2⁻²⁰)`, 2e-6 low, inside the f32
/// slack of its test, and saves two thirds of the time of running all 64.
fn args(scene: &str, strategy: &str, sampler: &str, spp: u32, size: u32, roulette: bool) -> Args {
    let mut a = sized_args(scene, strategy, sampler, (size, size), spp, seed(), &[]);
    if !roulette {
        (a.roulette, a.max_depth) = (false, 20);
    }
    a
}

/// The arguments of a `w × h` render of `scene` by `strategy` with `sampler`, `extra`
/// appended.
fn sized_args(
    scene: &str,
    strategy: &str,
    sampler: &str,
    (w, h): (u32, u32),
    spp: u32,
    render_seed: u64,
    extra: &[&str],
) -> Args {
    let mut v: Vec<String> = [
        "pathtracer",
        "--scene",
        scene,
        "--strategy",
        strategy,
        "--sampler",
        sampler,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    v.extend([
        "--spp".into(),
        spp.to_string(),
        "--width".into(),
        w.to_string(),
        "--height".into(),
        h.to_string(),
        "--seed".into(),
        render_seed.to_string(),
    ]);
    v.extend(extra.iter().map(|s| s.to_string()));
    Args::parse_from(v)
}

fn render_quiet(a: &Args, threads: usize) -> (Scene, Vec<Vec3>, Film) {
    let scene = a.scene().unwrap();
    let tracer = PathTracer {
        scene: &scene,
        integrator: a.integrator(),
    };
    let size = (scene.width, scene.height);
    let film = render(
        &scene.camera,
        size,
        &a.sampling,
        &tracer,
        threads,
        &ProgressBar::hidden(),
    );
    (scene, film.pixels.clone(), film)
}

/// Renders `scene` at `w × h` with the independent sampler (whose per-pixel standard
/// errors are honest) and the render seed `render_seed`; returns the image's statistics.
fn independent_render(
    scene: &str,
    strategy: &str,
    size: (u32, u32),
    spp: u32,
    render_seed: u64,
) -> Film {
    let (_, image, summary) = render_quiet(
        &sized_args(scene, strategy, "independent", size, spp, render_seed, &[]),
        2,
    );
    assert!(
        image.iter().all(|c| c.is_finite()) && summary.non_finite == 0,
        "{scene}, {strategy}: non-finite pixels"
    );
    summary
}

/// The path tracer through the library's check of an integrator
/// (`testing::verify_integrator`): twelve analytic scenes with closed forms — grey furnaces
/// of the library's BSDFs, white furnaces with glass and a mirror (one seen from inside the
/// glass, where a refraction without η² shows), a closed furnace (every bounce depth and
/// roulette), direct light from a quad behind a screen, from a quad and a sphere light, and
/// from a sky with a sun, lamps that reflect — every region of every scene against its closed form, all at a
/// family-wise 1 % (Šidák, over the four estimators here too). MIS with roulette (the
/// default) and without; light sampling with 4 times the paths (the furnaces' sky is all
/// around, and half its samples fall behind the surface: at the defaults it resolves
/// 2.5–3.4 % where the harness asks 2 %) and BSDF sampling with 8 times, but for the sun (it
/// finds a small light only by chance: at the defaults it cannot resolve the direct
/// scenes; at 8 times the quad behind the screen resolves 1.6 %). What each scene catches, and the smallest bias it
/// detects, are the harness's (`pathmath::testing`'s detection table: the MIS weight
/// without the light's selection probability, emission counted twice, roulette without
/// 1/q, a refraction without η², shadow rays that ignore occluders, are blocked by their
/// light or let a lamp light itself, a forgotten cosine, a path that stops at a delta
/// bounce).
#[test]
fn the_tracer_passes_the_librarys_integrator_check() {
    // BSDF sampling leaves out the last scene, the sun: it finds a light of 10⁻³ sr only by
    // chance, and would need 20 times the paths there.
    let all = analytic_scenes();
    let (without_sun, sun) = all.split_at(all.len() - 1);
    assert_eq!(sun[0].name, "direct: a sky with a sun");
    let configs = [
        (Strategy::Mis, true, 1, all),
        (Strategy::Mis, false, 1, all),
        (Strategy::Light, true, 4, all),
        (Strategy::Bsdf, true, 8, without_sun),
    ];
    for (strategy, roulette, effort, scenes) in configs {
        let integrator = Integrator {
            strategy,
            max_depth: 64,
            roulette,
        };
        let checks = IntegratorChecks::default()
            .seed(render_seed(40 + strategy as u64 * 2 + roulette as u64))
            .tests(configs.len())
            .effort(effort);
        let report = verify_integrator_on(
            |s, ray, sampler, choices| {
                radiance((&s.shapes, &s.lights), &integrator, ray, sampler, choices)
            },
            scenes,
            &checks,
        );
        assert!(
            report.passed(),
            "{strategy:?}, roulette {roulette}:\n{report}"
        );
    }
}

/// The QMC samplers feed the same estimator: in the furnace, 1/(1 − ρ) = 2 in every pixel
/// with stratified, Halton and Sobol points (MIS, roulette), the image's mean (24² pixels
/// × 512 paths) within a family-wise 1 % (Šidák over the three; the per-path standard
/// errors overstate QMC's error, so the check is conservative) of 2, at 5 standard errors
/// ≤ 0.5 % (asserted). A sampler that repeated or correlated a path's dimensions with the
/// camera's (a wrong dimension count) biases it.
#[test]
fn the_furnace_is_two_with_every_sampler() {
    let z_max = z_critical(3);
    for sampler in ["stratified", "halton", "sobol"] {
        let (_, image, film) = render_quiet(&args("furnace", "mis", sampler, 512, 24, true), 2);
        assert!(film.non_finite == 0 && image.iter().all(|c| c.is_finite()));
        let (mean, se) = region(&film, 24, 0..24, 0..24);
        assert!(
            5.0 * se <= 0.005 * 2.0,
            "{sampler}: standard error {se} cannot see 0.5 %"
        );
        assert!(
            mean.is_finite() && (mean - 2.0).abs() <= z_max * se,
            "{sampler}: mean {mean} ± {se}"
        );
    }
}

/// `--max-depth D` means at most D bounces for every estimator (pbrt's `maxDepth`): in the
/// furnace without roulette the image is then exactly the partial sum Σ_{k ≤ D} ρ^k —
/// 1 (emission only), 1.5 (direct light), 1.875 — whichever strategy found the light
/// (stopping BSDF paths one bounce short of light sampling's gives 1.75 against 1.875 at
/// D = 3, a 6.7 % difference). Whole-image means of 16² pixels × 1024 paths, each against
/// its partial sum at 5 standard errors ≤ 0.5 % of it (asserted), within a family-wise
/// 1 % over the 3 × 3 comparisons (Šidák, |z| ≤ 3.26; BSDF sampling is zero-variance
/// here, so its tolerance is the f32 rounding of a few terms, 1e-5).
#[test]
fn max_depth_bounds_the_bounces_of_every_estimator() {
    let z_max = z_critical(3 * 3);
    for (depth, truth) in [(0u32, 1.0f64), (1, 1.5), (3, 1.875)] {
        for strategy in ["bsdf", "light", "mis"] {
            let mut a = args("furnace", strategy, "independent", 1024, 16, false);
            a.max_depth = depth;
            let (_, image, summary) = render_quiet(&a, 2);
            assert!(summary.non_finite == 0 && image.iter().all(|c| c.is_finite()));
            let (mean, se) = region(&summary, 16, 0..16, 0..16);
            assert!(
                5.0 * se <= 0.005 * truth,
                "{strategy}, depth {depth}: standard error {se} cannot see a 0.5 % error"
            );
            assert!(
                mean.is_finite() && (mean - truth).abs() <= z_max * se + 1e-5,
                "{strategy}, max depth {depth}: mean {mean} ± {se}, expected {truth}"
            );
        }
    }
}

/// The thin lens of `--aperture`: autofocus finds the Cornell box's back wall through the
/// centre of the image (eye at z = 3.9, wall at z = −1: 4.9, to f32 rounding of a
/// ~5-unit intersection, 1e-5), and in the furnace — where every ray, from any point of
/// the lens, sees radiance 2 — BSDF sampling without roulette still returns 2 in every
/// pixel up to rounding (the 1e-5 of the furnace test above): lens rays start inside the
/// sphere and leave the eye's neighbourhood as they should. A lens that put rays outside
/// the furnace, or a NaN from the disk warp, fails it.
#[test]
fn a_thin_lens_autofocuses_and_sees_the_furnace() {
    let parse = |extra: &[&str]| {
        let mut v = vec!["pathtracer", "--spp", "16", "--width", "8", "--height", "8"];
        v.extend_from_slice(extra);
        Args::parse_from(v)
    };
    let scene = parse(&["--scene", "cornell", "--aperture", "0.1"])
        .scene()
        .unwrap();
    let d = scene.camera.focus_distance();
    assert!(
        d.is_finite() && (d - 4.9).abs() < 1e-5 && scene.camera.aperture_radius() == 0.1,
        "autofocus at {d}"
    );
    let a = parse(&[
        "--scene",
        "furnace",
        "--strategy",
        "bsdf",
        "--no-roulette",
        "--max-depth",
        "20",
        "--aperture",
        "0.3",
        "--focus-distance",
        "0.5",
    ]);
    let (scene, image, summary) = render_quiet(&a, 2);
    assert_eq!(scene.camera.aperture_radius(), 0.3);
    let truth = reference::furnace(0.5) as f32;
    assert!(
        summary.non_finite == 0
            && image.iter().all(|c| c.is_finite()
                && (c.max_element() - truth).abs() <= 1e-5
                && (c.min_element() - truth).abs() <= 1e-5)
    );
}

/// Independent batches of each region test's render: a region's standard error comes
/// from the spread of its 32 batch means (Student t, 31 degrees of freedom), not from the
/// per-path variances. Measured over 11 independent full renders of smallpt's scene, the
/// per-path standard errors understated the actual spread of region means by up to 1.65×
/// in the regions lit through the glass sphere (rare paths with large weights: the
/// sample variance of a heavy-tailed path value is usually low), where the normal test
/// then failed several times more often than its level. Batch means of 37 000 paths are
/// close to normal there, and their spread contains what the rare paths do.
const BATCHES: u32 = 32;

/// The Cornell box: MIS converges to the image of BSDF sampling (an
/// independent unbiased estimator: it never samples a light, so no light-sampling error
/// can reach it; on this scene it agrees with a production renderer's path tracer),
/// region by region. The reference is stored (`../render/references/cornell-32x32-bsdf.txt`:
/// 10⁹ paths of this tracer's BSDF sampling, written by `write_region_reference` as its
/// header says; 0.015 % standard error over the image and ≤ 0.14 % in any of the 4 × 4
/// regions), so only the estimator under test is rendered here.
///
/// Resolution (asserted): MIS at 5 standard errors ≤ 0.5 % over the image, ≤ 1 % in each
/// of 2 × 2 regions and ≤ 2 % of the image's mean (or the region's, if brighter) in each
/// of 4 × 4 (`compare_with_stored`), standard errors from 32 batch means ([`BATCHES`]).
/// 61 440 paths per pixel: the bottom-right quarter (the caustic of the glass sphere) has
/// a batch standard error of 0.14 % there, 0.71 of the 0.2 % allowed. Light sampling
/// alone is held to the closed forms (`the_tracer_passes_the_librarys_integrator_check`) and to
/// smallpt's and the sky scene's references; here it would double the test's cost for
/// what MIS, which takes every light sample too, already sees. What it catches: shadow rays that let the light hide itself from the
/// ceiling around it (−1.9 % over the image for MIS, 30 standard errors, when a shadow
/// ray that ignores the light's own surface was put back); any lost part of the
/// two-sided light's upper face (a tenth of the image's light comes through the 2 cm
/// gap).
#[test]
fn cornell_box_agrees_with_bsdf_sampling_region_by_region() {
    let table = stored_regions(include_str!("../render/references/cornell-32x32-bsdf.txt"));
    agree_with_stored("cornell", (32, 32), &table, &[("mis", 61440, 0.005)]);
}

/// The Cornell box with a rough gold sphere (the library's `RoughConductor`, GGX α = 0.2):
/// MIS against BSDF sampling (`references/cornell-gold-32x32-bsdf.txt`: 2.7·10⁸
/// BSDF-sampled paths), region by region, so that the rough conductor's `eval` (which
/// MIS's light samples use), its `sample` weights (which BSDF sampling uses) and its
/// `pdf` (in the MIS weights) are checked against each other through whole paths.
/// Resolution (asserted by `compare_with_stored`): at 5 standard errors 1 % over the
/// image, 2 % in each 2 × 2 region, 4 % in each 4 × 4 one, with 24 576 paths per pixel.
/// The gold's sample weight with the cosine dropped (`f/p`) fails it: MIS +4.8 % over
/// the image (74 standard errors).
#[test]
fn a_rough_gold_sphere_agrees_with_bsdf_sampling_region_by_region() {
    let table = stored_regions(include_str!(
        "../render/references/cornell-gold-32x32-bsdf.txt"
    ));
    agree_with_stored("cornell-gold", (32, 32), &table, &[("mis", 24576, 0.01)]);
}

/// The sky scene (glass, rough gold and white spheres on a floor under the procedural
/// sky, `scenes::sky`): MIS and light sampling against BSDF sampling, which never samples
/// the sky (`references/sky-32x32-bsdf.txt`: 10⁹ BSDF-sampled paths, 0.016 % standard
/// error over the image, ≤ 0.09 % in any 4 × 4 region), region by region. So the
/// environment light's sample, its density in the MIS weights, its frame and its
/// radiance lookup are checked against what BSDF-sampled rays see when they escape.
/// Resolution (asserted by `compare_with_stored`): at 5 standard errors 0.5 % over the
/// image, 1 % in each 2 × 2 region, 2 % in each 4 × 4, with 12 288 paths per pixel (the
/// largest batch standard error, light sampling's under the glass sphere, is 0.74 of the
/// allowed). What it catches: the sky sampled in a frame turned the wrong way (MIS −29 %
/// over the image, 860 standard errors); its density 5 % high (light sampling −3.3 %).
#[test]
fn a_sky_lit_scene_agrees_with_bsdf_sampling_region_by_region() {
    let table = stored_regions(include_str!("../render/references/sky-32x32-bsdf.txt"));
    agree_with_stored(
        "sky",
        (32, 32),
        &table,
        &[("mis", 12288, 0.005), ("light", 12288, 0.005)],
    );
}

/// Renders `scene` with each `(strategy, spp, resolution)` and checks every one against
/// the stored reference `table` (`compare_with_stored`), all at a family-wise 1 %, each
/// comparison beyond it tried again on independent batches of 2× the paths
/// (`retry_flagged`).
fn agree_with_stored(
    scene: &str,
    size: (u32, u32),
    table: &[(u32, u32, u32, f64, f64)],
    configs: &[(&str, u32, f64)],
) {
    // The batches of a render of `spp` paths per pixel, with render seeds from `stream`.
    let compare = |stream: u64, strategy: &str, spp: u32, resolution: f64| {
        assert_eq!(
            spp % BATCHES,
            0,
            "{strategy}: {spp} spp do not split into {BATCHES} batches"
        );
        let batches: Vec<Film> = (0..BATCHES)
            .map(|b| {
                let seed = render_seed(1000 * stream + b as u64);
                independent_render(scene, strategy, size, spp / BATCHES, seed)
            })
            .collect();
        let what = format!("{scene}, {strategy} vs the reference");
        compare_with_stored(&what, &batches, size, table, resolution)
    };
    let mut all = Vec::new();
    let mut runs: Vec<(_, Box<dyn Fn() -> _>)> = Vec::new();
    for (stream, &(strategy, spp, resolution)) in configs.iter().enumerate() {
        let comparisons = compare(stream as u64 + 1, strategy, spp, resolution);
        // The retry: 2× the paths, other seeds (a bias at the resolution is then ≥ 7
        // standard errors).
        let retry = move || compare(stream as u64 + 101, strategy, 2 * spp, resolution);
        runs.push((all.len()..all.len() + comparisons.len(), Box::new(retry)));
        all.extend(comparisons);
    }
    let family = all.len();
    retry_flagged(&mut all, family, runs);
    assert_agree(&all, family);
}

/// smallpt's scene, seen through smallpt's view (a pinhole with its field of view and
/// near clip): our MIS and light sampling converge to the image of
/// smallpt's own estimator — no light sampling, Schlick's glass split at the first two
/// bounces, its roulette — through the same pinhole, region by region
/// (`../render/references/smallpt-32x24-smallpt.txt`: 6·10⁸ paths of the `smallpt`
/// example's port of smallpt's `radiance`, through a box filter and unclamped, written by
/// `smallpt --regions` as its header says). This is what makes "renders smallpt's scene"
/// a test rather than a claim.
///
/// Resolution (asserted): MIS and light sampling at 5 standard errors ≤ 0.5 % over the
/// image, ≤ 1 % in each of 2 × 2 regions and ≤ 2 % of the image's mean (or the
/// region's, if brighter) in each of 4 × 4; standard errors from 32 batch means ([`BATCHES`]). What it catches: shadow rays that
/// stop short and let light through the ceiling next to the light's seam (+2.8 % over
/// the image, +5–8 % along the floor); a visible cap whose density is not the mixture's;
/// a glass that is not smallpt's (the exact Fresnel reflectance makes the glass sphere
/// 0.57 % brighter, 0.5 % of the image mean: below this test, which is why the scene's
/// glass is built as smallpt's and the library verifies `Dielectric::schlick`).
#[test]
fn smallpt_scene_agrees_with_smallpts_estimator_region_by_region() {
    let table = stored_regions(include_str!(
        "../render/references/smallpt-32x24-smallpt.txt"
    ));
    agree_with_stored(
        "smallpt",
        (32, 24),
        &table,
        &[("mis", 24576, 0.005), ("light", 24576, 0.005)],
    );
}

#[test]
fn the_image_does_not_depend_on_the_thread_count() {
    for sampler in ["independent", "sobol"] {
        let a = args("cornell", "mis", sampler, 4, 20, true);
        let (_, one, s1) = render_quiet(&a, 1);
        let (_, three, s3) = render_quiet(&a, 3);
        assert!(
            one == three,
            "{sampler}: images differ between 1 and 3 threads"
        );
        assert!(s1.stats.iter().zip(&s3.stats).all(|(a, b)| a == b));
    }
}

#[test]
fn every_scene_renders_under_every_strategy_and_sampler_without_nan() {
    for scene in [
        "cornell",
        "cornell-gold",
        "veach",
        "smallpt",
        "furnace",
        "direct-quad",
        "direct-sphere",
    ] {
        for strategy in ["bsdf", "light", "mis"] {
            for sampler in ["independent", "stratified", "halton", "sobol"] {
                let (_, image, summary) =
                    render_quiet(&args(scene, strategy, sampler, 4, 8, true), 2);
                assert!(
                    image
                        .iter()
                        .all(|c| c.is_finite() && c.min_element() >= 0.0),
                    "{scene}, {strategy}, {sampler}"
                );
                assert_eq!(summary.non_finite, 0, "{scene}, {strategy}, {sampler}");
            }
        }
    }
}

/// smallpt's view: the ray through each pixel's centre has smallpt's direction
/// `cx ((x + ½)/w − ½) + cy ((y + ½)/h − ½) + dir` (y up; `cx = (0.5135 w/h, 0, 0)`,
/// `cy = 0.5135 normalize(cx × dir)`), within 10⁻⁶, and starts 140 units along it from
/// the eye (what g++'s smallpt computes: `d.norm()` normalises d before `cam.o + d*140`).
#[test]
fn smallpts_view_is_smallpts() {
    let (w, h) = (256u32, 192u32);
    let scene = scenes::build("smallpt", Some((w, h)), None).unwrap();
    let dir = DVec3::new(0.0, -0.042612, -1.0).normalize();
    let cx = DVec3::new(w as f64 * 0.5135 / h as f64, 0.0, 0.0);
    let cy = cx.cross(dir).normalize() * 0.5135;
    let eye = Vec3::new(50.0, 52.0, 295.6);
    for (x, y) in [(0u32, 0u32), (3, 100), (128, 96), (255, 191)] {
        let d = (cx * ((x as f64 + 0.5) / w as f64 - 0.5)
            + cy * ((y as f64 + 0.5) / h as f64 - 0.5)
            + dir)
            .normalize();
        // Our rows run top to bottom, smallpt's y up.
        let film = pathmath::camera::Camera::film((x, h - 1 - y), Vec2::splat(0.5), w, h);
        let ray = scene.camera.ray(film, Vec2::splat(0.5));
        assert!(
            (ray.direction.as_dvec3() - d).length() < 1e-6,
            "({x}, {y}): {} vs {d}",
            ray.direction
        );
        assert!(
            ((ray.origin - eye).length() - 140.0).abs() < 1e-3
                && (ray.origin - eye).normalize().dot(ray.direction) > 1.0 - 1e-6
        );
    }
}

#[test]
fn veach_lights_have_equal_power() {
    // Power of a spherical light of radius r and radiance L: Φ = π L · 4π r².
    let scene = scenes::veach((96, 64));
    let powers: Vec<f64> = scene
        .lights
        .area_lights()
        .iter()
        .map(|a| match a.light {
            pathmath::light::Light::Sphere(s) => a.radiance.x as f64 * s.radius() * s.radius(),
            _ => 0.0,
        })
        .collect();
    assert_eq!(powers.len(), 4);
    for p in &powers {
        assert!((p / powers[0] - 1.0).abs() < 0.01, "{powers:?}");
    }
}

#[test]
fn bad_arguments_are_refused_and_outputs_encode() {
    let parse =
        |v: &[&str]| Args::try_parse_from(std::iter::once("pathtracer").chain(v.iter().copied()));
    for bad in [
        &["--spp", "0"][..],
        &["--width", "0"],
        &["--spp", "many"],
        &["--strategy", "magic"],
        &["--bogus"],
        &["--max-depth", "4097"],
    ] {
        assert!(parse(bad).is_err(), "{bad:?} was accepted");
    }
    assert!(parse(&["--max-depth", "4096"]).is_ok());
    let a = parse(&["--scene", "nowhere"]).unwrap();
    assert!(run(&a).unwrap_err().contains("unknown scene"));
    let a = parse(&[
        "--out",
        "/nonexistent-dir/x.png",
        "--spp",
        "1",
        "--width",
        "4",
        "--height",
        "4",
    ])
    .unwrap();
    assert!(run(&a).is_err(), "an unwritable output must be refused");
    let a = parse(&["--out", "x.tiff"]).unwrap();
    assert!(run(&a).is_err(), "an unknown extension must be refused");
    // PFM: header and 3 floats per pixel.
    let img = vec![Vec3::new(1.0, 2.0, 3.0); 6];
    let pfm = encode_image(std::path::Path::new("a.pfm"), &img, 3, 2, srgb_byte).unwrap();
    assert!(pfm.starts_with(b"PF\n3 2\n-1.0\n") && pfm.len() == 12 + 6 * 12);
    assert!(
        encode_image(std::path::Path::new("a.exr"), &img, 3, 2, srgb_byte)
            .unwrap()
            .starts_with(&[0x76, 0x2f, 0x31, 0x01])
    );
    assert_eq!(srgb_byte(1.0), 255);
    assert_eq!(srgb_byte(0.0), 0);
}

/// `--env FILE` lights the sky scene with the file: a 4 × 2 Radiance `.hdr` of
/// radiance (1, 0.5, 0.25) (exact in RGBE) written with the `image` crate; the camera's
/// top row looks above the horizon, where the floor ends, so its rays see the sky itself,
/// with weight 1 under every strategy: exactly the file's radiance (the procedural sky
/// there is blue). A missing file is a clear error.
#[test]
fn an_env_file_lights_the_sky_scene() {
    let c = [1.0f32, 0.5, 0.25];
    let img = image::Rgb32FImage::from_fn(4, 2, |_, _| image::Rgb(c));
    let path = std::env::temp_dir().join(format!("pathtracer-env-{}.hdr", std::process::id()));
    image::DynamicImage::ImageRgb32F(img).save(&path).unwrap();
    let env = ["--env", path.to_str().unwrap()];
    let a = sized_args("sky", "mis", "independent", (8, 8), 1, 1, &env);
    let (_, image, _) = render_quiet(&a, 1);
    std::fs::remove_file(&path).ok();
    for (x, px) in image[..8].iter().enumerate() {
        assert_eq!(*px, Vec3::from_array(c), "top row, pixel {x}");
    }
    let a = sized_args(
        "sky",
        "mis",
        "independent",
        (8, 8),
        1,
        1,
        &["--env", "/nonexistent.hdr"],
    );
    assert!(
        a.scene()
            .err()
            .expect("a missing sky is refused")
            .contains("cannot read the sky")
    );
}

/// A PFM holds the image as a reader expects it (`scripts/mse.py` reads them): the
/// header, then little-endian f32 RGB, the bottom row first.
#[test]
fn pfm_rows_run_bottom_to_top() {
    let (w, h) = (5u32, 3u32);
    let image: Vec<Vec3> = (0..w * h)
        .map(|k| Vec3::new(k as f32, 0.5 / (k + 1) as f32, -(k as f32) * 1e-3))
        .collect();
    let pfm = encode_image(std::path::Path::new("a.pfm"), &image, w, h, srgb_byte).unwrap();
    let header = b"PF\n5 3\n-1.0\n";
    assert!(pfm.starts_with(header) && pfm.len() == header.len() + (12 * w * h) as usize);
    let value = |k: usize| f32::from_le_bytes(pfm[header.len() + 4 * k..][..4].try_into().unwrap());
    for (k, c) in image.iter().enumerate() {
        let (x, y) = (k % w as usize, k / w as usize);
        let at = 3 * ((h as usize - 1 - y) * w as usize + x);
        assert_eq!(
            Vec3::new(value(at), value(at + 1), value(at + 2)),
            *c,
            "pixel ({x}, {y})"
        );
    }
}

/// Writes the region table of a long render — `k rx ry mean se` for the whole image
/// (k = 1) and the k × k regions, k = 2, 4 — to the file `PATHTRACER_REFERENCE_OUT`, with
/// the command that wrote it in its header. Run by hand to make a stored reference, e.g.
/// `PATHTRACER_REFERENCE=cornell,bsdf,32,32,1048576
/// PATHTRACER_REFERENCE_OUT=examples/render/references/cornell-32x32-bsdf.txt cargo test
/// --release --example pathtracer -- --ignored write_region_reference`.
#[test]
#[ignore]
fn write_region_reference() {
    let spec =
        std::env::var("PATHTRACER_REFERENCE").expect("PATHTRACER_REFERENCE=scene,strategy,w,h,spp");
    let out = std::env::var("PATHTRACER_REFERENCE_OUT").expect("PATHTRACER_REFERENCE_OUT=file");
    let f: Vec<&str> = spec.split(',').collect();
    let (w, h, spp): (u32, u32, u32) = (
        f[2].parse().unwrap(),
        f[3].parse().unwrap(),
        f[4].parse().unwrap(),
    );
    // The render seed: seed() · 1000 + 999, distinct from every test render's.
    let render_seed = seed() * 1000 + 999;
    let s = independent_render(f[0], f[1], (w, h), spp, render_seed);
    let mut table = format!(
        "# {} {w}x{h}, --strategy {} --sampler independent, {spp} spp, render seed {render_seed}: \
         `PATHTRACER_REFERENCE={spec} PATHTRACER_REFERENCE_OUT=<this file> cargo test --release \
         --example pathtracer -- --ignored write_region_reference`; k rx ry mean se\n",
        f[0], f[1]
    );
    for k in [1u32, 2, 4] {
        for ry in 0..k {
            for rx in 0..k {
                let (xs, ys) = (rx * w / k..(rx + 1) * w / k, ry * h / k..(ry + 1) * h / k);
                let (m, se) = region(&s, w, xs, ys);
                table.push_str(&format!("{k} {rx} {ry} {m:.9} {se:.9}\n"));
            }
        }
    }
    std::fs::write(&out, table).unwrap_or_else(|e| panic!("cannot write {out}: {e}"));
}

/// Are the per-pixel z-scores of the direct scenes standard normal, so that a per-pixel
/// critical value (|z| ≤ 4.80 over 6280 comparisons, as a closed-form test of pixels
/// would use) means the level it claims? Light sampling's paths are bounded but not normal, and a pixel's z divides by
/// an estimated standard error, so this is a question to measure, not to assume.
///
/// 40 renders of `direct-quad` (32² pixels × 2048 light-sampled paths, render seeds
/// distinct from the test's) give 40,960 z-scores against the closed form. Under a
/// normal z, the count beyond ±3 is Poisson with mean 0.0027 · 40,960 = 110.6 (55.3 a
/// side); each count must lie within 4 of its standard deviations of that mean (a side:
/// 55.3 ± 30; together, 110.6 ± 42: all three at a joint level ≲ 2·10⁻⁴).
///
/// What it detects: standard errors 10 % too small (the count beyond ±3 becomes 262, 3.6
/// of the bounds' widths out) or 10 % too large (40), and a skew that moves a side's
/// count by 55 %. Slow (~1 minute); run it with
/// `cargo test --release --example pathtracer pixel_z -- --ignored`.
#[test]
#[ignore]
fn pixel_z_scores_are_standard_normal() {
    let (w, h) = (32u32, 32u32);
    let scene = scenes::build("direct-quad", Some((w, h)), None).unwrap();
    let expected = reference::expected("direct-quad", &scene, 0.5).unwrap();
    let (mut above, mut below, mut n) = (0u32, 0u32, 0u32);
    for s in 0..40 {
        let summary = independent_render("direct-quad", "light", (w, h), 2048, 777_000 + s);
        for (p, e) in summary.stats.iter().zip(&expected) {
            let z = (p.mean() - e) / p.standard_error();
            assert!(z.is_finite(), "a pixel's z is not finite");
            above += u32::from(z > 3.0);
            below += u32::from(z < -3.0);
            n += 1;
        }
    }
    // P(z > 3) for a standard normal.
    let tail = 0.5 * statrs::function::erf::erfc(3.0 / 2f64.sqrt());
    let side = tail * n as f64;
    println!("beyond +3: {above}, beyond -3: {below}; a normal z gives {side:.1} a side");
    for (what, count, mean) in [
        ("above +3", above, side),
        ("below -3", below, side),
        ("beyond ±3", above + below, 2.0 * side),
    ] {
        let bound = 4.0 * mean.sqrt();
        assert!(
            (count as f64 - mean).abs() <= bound,
            "{count} z-scores {what}, where a normal z gives {mean:.1} ± {bound:.1}"
        );
    }
}
