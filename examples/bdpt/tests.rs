//! The bdpt example's tests: bidirectional path tracing against closed forms (the
//! furnace, direct light from a quad and a sphere) and against stored references by
//! other estimators region by region (the `pathtracer` example's), and the program's
//! plumbing. The scenes are the renderers' shared ones; their shapes, shadow rays, light
//! samples and emission sampling are the library's (`tests/shape.rs`, `tests/light.rs`).

use clap::Parser;
use glam::Vec3;
use indicatif::ProgressBar;

use crate::Args;
use crate::bdpt::Bidir;
use crate::film::Film;
use crate::scenes::Scene;
use crate::{render_bidir, run, scenes};

#[path = "../render/agree.rs"]
mod agree;
#[path = "../render/reference.rs"]
mod reference;
use agree::*;

/// The arguments of a render of `scene` at `w × h` with `sampler`, `extra` appended.
fn args(
    scene: &str,
    sampler: &str,
    (w, h): (u32, u32),
    spp: u32,
    render_seed: u64,
    extra: &[&str],
) -> Args {
    let mut v: Vec<String> = ["bdpt", "--scene", scene, "--sampler", sampler]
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
    let bidir = a.bidir(&scene).unwrap();
    let film = render_bidir(&scene, &bidir, a, threads, &ProgressBar::hidden());
    (scene, film.pixels.clone(), film)
}

/// Renders `batches` independent images of `scene` by bidirectional path tracing (`extra`
/// arguments appended) and returns each as a [`Film`] whose statistics hold the image's
/// values — light tracing's splats included, which the per-pixel path statistics of a
/// bidirectional render leave out — for the batch-means comparisons.
fn bdpt_batches(
    scene: &str,
    sampler: &str,
    (w, h): (u32, u32),
    spp: u32,
    batches: u32,
    stream: u64,
    extra: &[&str],
) -> Vec<Film> {
    (0..batches)
        .map(|b| {
            let (_, image, summary) = render_quiet(
                &args(
                    scene,
                    sampler,
                    (w, h),
                    spp,
                    render_seed(1000 * stream + b as u64),
                    extra,
                ),
                2,
            );
            assert!(
                image
                    .iter()
                    .all(|c| c.is_finite() && c.min_element() >= 0.0)
                    && summary.non_finite == 0,
                "{scene}: non-finite or negative pixels"
            );
            let stats = image
                .iter()
                .map(|c| {
                    let mut st = pathmath::estimate::RunningStats::new();
                    st.push(((c.x + c.y + c.z) / 3.0) as f64);
                    st
                })
                .collect();
            Film {
                stats,
                ..Film::default()
            }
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
        (
            "furnace",
            (16, 16),
            32,
            &["--no-roulette", "--max-depth", "3"],
            1.875,
        ),
        ("direct-quad", (32, 32), 64, &[], 0.0),
        ("direct-sphere", (32, 32), 64, &[], 0.0),
    ];
    for (stream, &(scene_name, (w, h), spp, extra, partial)) in cases.iter().enumerate() {
        for (j, sampler) in ["independent", "sobol"].into_iter().enumerate() {
            let batches = bdpt_batches(
                scene_name,
                sampler,
                (w, h),
                spp,
                16,
                10 * stream as u64 + j as u64,
                extra,
            );
            let scene = scenes::build(scene_name, Some((w, h)), None).unwrap();
            let albedo = scenes::FURNACE_ALBEDO as f64;
            let mut expected = reference::expected(scene_name, &scene, albedo).unwrap();
            if partial > 0.0 {
                expected.iter_mut().for_each(|e| *e = partial);
            }
            let truth = expected.iter().sum::<f64>() / expected.len() as f64;
            let k = if scene_name == "furnace" { 1 } else { 4 };
            let regions = (0..k * k)
                .map(|r| (r % k, r / k, k))
                .chain(std::iter::once((0, 0, 1)));
            for (rx, ry, k) in regions {
                let (xs, ys) = (rx * w / k..(rx + 1) * w / k, ry * h / k..(ry + 1) * h / k);
                let exact = ys
                    .clone()
                    .flat_map(|y| xs.clone().map(move |x| (y * w + x) as usize))
                    .map(|i| expected[i])
                    .sum::<f64>()
                    / (xs.len() * ys.len()) as f64;
                let (m, se) = batch_mean(&batches, w, xs, ys);
                let c = Comparison {
                    what: format!(
                        "bdpt, {scene_name} {extra:?}, {sampler}, {k}×{k} region ({rx}, {ry}): {m:.5} ± {se:.5} vs closed form {exact:.5}"
                    ),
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
/// through (+14.7 % over the Cornell box, 146 standard errors; checked). Samples: 768 and 512 per pixel in
/// each of the 16 renders; at 256 for smallpt's scene, the 4 × 4 region holding most of
/// the mirror sphere came out at 0.82–1.03 of its allowed standard error over 7 seeds
/// (16 batch means of a heavy-tailed region estimate their own spread loosely), and
/// failed the resolution check once. Densities through a delta vertex left
/// as the 0 they are stored as, instead of cancelling: +8.7 % over the Cornell box (89
/// standard errors; checked).
#[test]
fn bdpt_agrees_with_other_estimators_region_by_region() {
    let mut all = Vec::new();
    let cornell = stored_regions(include_str!("../render/references/cornell-32x32-bsdf.txt"));
    all.extend(compare_with_stored(
        "cornell, bdpt vs the reference",
        &bdpt_batches("cornell", "independent", (32, 32), 768, 16, 100, &[]),
        (32, 32),
        &cornell,
        0.01,
    ));
    let smallpt = stored_regions(include_str!(
        "../render/references/smallpt-32x24-smallpt.txt"
    ));
    all.extend(compare_with_stored(
        "smallpt, bdpt vs the reference",
        &bdpt_batches("smallpt", "independent", (32, 24), 512, 16, 101, &[]),
        (32, 24),
        &smallpt,
        0.01,
    ));
    let family = all.len();
    assert_agree(&all, family);
}

#[test]
fn the_image_does_not_depend_on_the_thread_count() {
    // Light tracing adds to other tiles' pixels from every thread: the splats' exact sums
    // keep the image the same.
    for scene in ["cornell", "smallpt"] {
        let a = args(scene, "sobol", (20, 20), 4, 0, &[]);
        let (_, one, _) = render_quiet(&a, 1);
        let (_, three, _) = render_quiet(&a, 3);
        assert!(
            one == three,
            "bdpt, {scene}: images differ between 1 and 3 threads"
        );
    }
}

/// `--only` renders one family of strategies' weighted share: the four images of a seed
/// add up to its whole render. Each pixel of the whole is the mean of its samples' sums
/// over ≲ 10³ strategies, the four images the same terms grouped otherwise, all
/// non-negative; the splats are exact fixed-point sums rounded once to f32 in each image:
/// the two sides differ by reassociation alone, ≲ 10³ f32 roundings (~6·10⁻⁵ relative),
/// so 10⁻⁴ relative (plus 10⁻⁶ for black pixels). A family left out or added twice moves
/// the pixels it lights by its whole share there; for the sum to test each family, each
/// must carry far more than that tolerance of the image: at least 1 %, checked too (the
/// shares at this size: Cornell 50 / 26 / 5.4 / 19 %, smallpt's scene 38 / 24 / 14 / 24 %
/// for emission / NEE / connections / light tracing).
#[test]
fn the_four_families_of_strategies_add_up_to_the_image() {
    for scene in ["cornell", "smallpt"] {
        let render =
            |extra: &[&str]| render_quiet(&args(scene, "sobol", (24, 24), 8, 5, extra), 2).1;
        let whole = render(&[]);
        let families =
            ["emission", "nee", "connection", "light-tracing"].map(|f| render(&["--only", f]));
        let mean =
            |im: &[Vec3]| im.iter().map(|c| c.element_sum() as f64).sum::<f64>() / im.len() as f64;
        for (k, want) in whole.iter().enumerate() {
            let sum: Vec3 = families.iter().map(|im| im[k]).sum();
            assert!(
                want.is_finite()
                    && (sum - *want).abs().max_element() <= 1e-4 * want.max_element() + 1e-6,
                "{scene}, pixel {k}: the families add up to {sum}, the whole render is {want}"
            );
        }
        for (f, im) in ["emission", "nee", "connection", "light-tracing"]
            .iter()
            .zip(&families)
        {
            let share = mean(im) / mean(&whole);
            assert!(
                share.is_finite() && share > 0.01,
                "{scene}: {f} carries {share} of the image"
            );
        }
    }
}

#[test]
fn every_scene_renders_under_every_sampler_without_nan() {
    for scene in [
        "cornell",
        "cornell-gold",
        "veach",
        "smallpt",
        "furnace",
        "direct-quad",
        "direct-sphere",
    ] {
        for sampler in ["independent", "stratified", "halton", "sobol"] {
            let (_, image, summary) = render_quiet(&args(scene, sampler, (8, 8), 4, 0, &[]), 2);
            assert!(
                image
                    .iter()
                    .all(|c| c.is_finite() && c.min_element() >= 0.0),
                "{scene}, {sampler}"
            );
            assert_eq!(summary.non_finite, 0, "{scene}, {sampler}");
        }
    }
}

#[test]
fn bad_arguments_are_refused() {
    let parse = |v: &[&str]| Args::try_parse_from(std::iter::once("bdpt").chain(v.iter().copied()));
    for bad in [
        &["--spp", "0"][..],
        &["--width", "0"],
        &["--spp", "many"],
        &["--strategy", "mis"],
        &["--bogus"],
        &["--max-depth", "257"],
    ] {
        assert!(parse(bad).is_err(), "{bad:?} was accepted");
    }
    assert!(parse(&["--max-depth", "256"]).is_ok());
    let small = ["--spp", "1", "--width", "4", "--height", "4"];
    let with = |extra: &[&str]| parse(&[&small[..], extra].concat()).unwrap();
    assert!(
        run(&with(&["--out", "/nonexistent-dir/x.png"])).is_err(),
        "an unwritable output must be refused"
    );
    assert!(
        run(&with(&["--out", "x.tiff"])).is_err(),
        "an unknown extension must be refused"
    );
    assert!(
        run(&with(&["--scene", "nowhere"]))
            .unwrap_err()
            .contains("unknown scene")
    );
    // Light subpaths start at the scene's lights, and join the eye at a pinhole.
    assert!(
        run(&with(&["--scene", "sky"]))
            .unwrap_err()
            .contains("skies")
    );
    let mut scene = scenes::build("cornell", Some((4, 4)), None).unwrap();
    scene.camera = scene.camera.with_lens(0.1, 3.0).unwrap();
    assert!(
        Bidir::new(&scene, 1, 64, true)
            .err()
            .unwrap()
            .contains("pinhole")
    );
}
