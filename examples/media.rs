//! §1.4 / §1.5 — Single scattering in a slab, sampled with the Henyey–Greenstein phase
//! function and the exponential free-flight distance, against its closed form.
//!
//! A collimated beam of unit irradiance enters a slab `0 ≤ z ≤ d` of a homogeneous
//! medium (extinction σt, scattering σs) along +z. Light scattered exactly once leaves
//! the far face with the radiance, at `μ = cos θ` from +z,
//!
//! `L(μ) μ = σs p(μ) ∫₀^d e^{−σt z} e^{−σt (d − z)/μ} dz
//!         = σs p(μ) μ e^{−σt d} (1 − e^{−σt d (1 − μ)/μ}) / (σt (1 − μ))`
//!
//! (`σs p(μ) e^{−σt d} d` at μ = 1): the beam reaches depth z attenuated by `e^{−σt z}`,
//! turns towards ω with the phase function's density, and leaves through the remaining
//! `(d − z)/μ`. The Monte Carlo estimate follows one photon per sample: a collision depth
//! from the exponential restricted to the slab (`pdf σt e^{−σt z}/(1 − e^{−σt d})`), a
//! direction from the phase function (so the weight is the albedo times the slab's
//! collision probability), and the escape probability `e^{−σt (d − z)/μ}`, tallied into
//! bins of μ. With uniform directions instead the weight carries `p(μ) · 4π`: the same
//! mean. Which has less variance depends on what is measured: for the transmitted flux,
//! phase sampling's standard error is a fifth of uniform directions' at g = 0.7 (it sends
//! photons where the forward lobe points, out of the far face) but 1.5× it at g = −0.3
//! (it sends most of them back, where they never reach the far face); per bin of μ,
//! uniform directions (uniform in μ) spread the error more evenly.
//!
//! `cargo run --release --example media [OUT_DIR]` prints each bin against the closed form
//! and writes `media_slab.{png,svg}`.

mod common;

use glam::{Vec2, Vec3};
use pathmath::sampling::{Exponential, HenyeyGreenstein, UniformSphere, Warp};
use plotters::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// The slab: extinction, scattering, thickness.
#[derive(Clone, Copy)]
struct Slab {
    sigma_t: f64,
    sigma_s: f64,
    depth: f64,
}

impl Slab {
    /// `L(μ) μ`, the single-scattered flux per solid angle leaving the far face (see the
    /// module docs), for a phase function of asymmetry g.
    fn exitant(&self, phase: &HenyeyGreenstein, mu: f64) -> f64 {
        let p = phase.pdf(Vec3::new(
            (1.0 - mu * mu).max(0.0).sqrt() as f32,
            0.0,
            mu as f32,
        )) as f64;
        let (st, d) = (self.sigma_t, self.depth);
        let path = if (1.0 - mu).abs() < 1e-9 {
            d
        } else {
            mu * (1.0 - (-st * d * (1.0 - mu) / mu).exp()) / (st * (1.0 - mu))
        };
        self.sigma_s * p * (-st * d).exp() * path
    }

    /// The mean of `L μ` over each of `bins` equal bins of μ ∈ (0, 1], by the midpoint rule
    /// on 1000 points per bin (the integrand is smooth in μ: its error is ~10⁻⁷ of it).
    fn binned(&self, phase: &HenyeyGreenstein, bins: usize) -> Vec<f64> {
        (0..bins)
            .map(|b| {
                (0..1000)
                    .map(|k| {
                        self.exitant(phase, (b as f64 + (k as f64 + 0.5) / 1000.0) / bins as f64)
                    })
                    .sum::<f64>()
                    / 1000.0
            })
            .collect()
    }
}

/// How the scattered direction is drawn.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Directions {
    /// From the phase function: weight 1.
    Phase,
    /// Uniform on the sphere: weight `p(ω) · 4π`.
    Uniform,
}

/// `n` photons: per bin of μ the estimate of `L μ` (the bin's tally over `n · 2π Δμ`) and
/// its standard error; and the transmitted single-scattered flux (all bins) with its
/// standard error.
fn simulate(
    slab: Slab,
    phase: &HenyeyGreenstein,
    directions: Directions,
    bins: usize,
    n: usize,
    seed: u64,
) -> (Vec<(f64, f64)>, (f64, f64)) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let flight = Exponential::new(slab.sigma_t as f32).expect("a positive extinction");
    // The exponential restricted to [0, d]: u scaled into the CDF's range below d.
    let collide = 1.0 - (-slab.sigma_t * slab.depth).exp();
    let weight = slab.sigma_s / slab.sigma_t * collide;
    let (mut sum, mut sum2) = (vec![0.0f64; bins], vec![0.0f64; bins]);
    let mut total2 = 0.0f64;
    for _ in 0..n {
        // Exponential::sample_1d maps u to −ln(u)/σt: u ∈ [e^{−σt d}, 1] gives z ∈ [0, d].
        let u: f64 = rng.random();
        let z = flight.sample_1d((1.0 - u * collide) as f32) as f64;
        let dir: Vec2 = Vec2::new(rng.random(), rng.random());
        let (w, p) = match directions {
            Directions::Phase => (phase.sample(dir), 1.0),
            Directions::Uniform => {
                let w = UniformSphere.sample(dir);
                (w, phase.pdf(w) as f64 * 4.0 * std::f64::consts::PI)
            }
        };
        let mu = w.z as f64;
        if !(mu > 0.0) || z > slab.depth {
            continue;
        }
        let v = weight * p * (-slab.sigma_t * (slab.depth - z) / mu).exp();
        let b = ((mu * bins as f64) as usize).min(bins - 1);
        sum[b] += v;
        sum2[b] += v * v;
        total2 += v * v;
    }
    let total = sum.iter().sum::<f64>() / n as f64;
    let total_se = ((total2 / n as f64 - total * total).max(0.0) / (n - 1) as f64).sqrt();
    let per = n as f64 * std::f64::consts::TAU / bins as f64;
    let binned = (0..bins)
        .map(|b| {
            // Each photon's tally in bin b is v or 0: its mean and standard error over n.
            let mean = sum[b] / n as f64;
            let var = (sum2[b] / n as f64 - mean * mean).max(0.0) / (n - 1) as f64;
            (sum[b] / per, var.sqrt() * n as f64 / per)
        })
        .collect();
    (binned, (total, total_se))
}

/// The largest |z| of the estimates against the closed form.
fn worst_z(estimates: &[(f64, f64)], exact: &[f64]) -> f64 {
    estimates
        .iter()
        .zip(exact)
        .map(|(&(m, se), &e)| ((m - e) / se).abs())
        .fold(0.0, f64::max)
}

fn main() -> common::Result {
    common::register_font();
    let dir = common::out_dir()?;
    let slab = Slab {
        sigma_t: 1.0,
        sigma_s: 0.8,
        depth: 1.0,
    };
    let bins = 20;
    let mut curves = Vec::new();
    for g in [0.7f32, -0.3] {
        let phase = HenyeyGreenstein::new(g)?;
        let exact = slab.binned(&phase, bins);
        println!(
            "g = {g}: single-scattered L·μ leaving the slab (σt = 1, σs = 0.8, d = 1), 10⁶ photons"
        );
        let mut est = Vec::new();
        let flux = exact.iter().sum::<f64>() * std::f64::consts::TAU / bins as f64;
        for directions in [Directions::Phase, Directions::Uniform] {
            let (e, (total, total_se)) = simulate(slab, &phase, directions, bins, 1_000_000, 7);
            let mean_se = e.iter().map(|x| x.1 / x.0.max(1e-300)).sum::<f64>() / bins as f64;
            println!(
                "  {directions:?} directions: largest |z| over the {bins} bins {:.2}; mean relative standard error of a bin {:.3} %; transmitted flux {total:.5} ± {total_se:.5} (closed form {flux:.5}, relative standard error {:.3} %)",
                worst_z(&e, &exact),
                100.0 * mean_se,
                100.0 * total_se / total
            );
            est.push(e);
        }
        for (b, x) in exact.iter().enumerate().step_by(4) {
            println!(
                "    μ ∈ [{:.2}, {:.2}): closed form {x:.5}, phase sampling {:.5} ± {:.5}",
                b as f64 / bins as f64,
                (b + 1) as f64 / bins as f64,
                est[0][b].0,
                est[0][b].1
            );
        }
        curves.push((g, exact, est.swap_remove(0)));
    }
    figure!(dir, "media_slab", (900, 560), |root| {
        root.fill(&WHITE)?;
        let top = curves
            .iter()
            .flat_map(|c| c.1.iter())
            .fold(0.0f64, |a, &b| a.max(b))
            * 1.1;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Single scattering out of a slab: closed form (lines), HG sampling (points, ±2 se)",
                common::caption_font(),
            )
            .margin(14)
            .x_label_area_size(46)
            .y_label_area_size(64)
            .build_cartesian_2d(0.0..1.0, 0.0..top)?;
        chart
            .configure_mesh()
            .x_desc("μ = cos θ at the far face")
            .y_desc("L μ (beam of unit irradiance)")
            .label_style(common::label_font())
            .draw()?;
        for (k, (g, exact, est)) in curves.iter().enumerate() {
            let colour = common::palette(k);
            let mid = |b: usize| (b as f64 + 0.5) / bins as f64;
            chart
                .draw_series(LineSeries::new(
                    exact.iter().enumerate().map(|(b, &x)| (mid(b), x)),
                    colour.stroke_width(2),
                ))?
                .label(format!("g = {g}"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            chart.draw_series(est.iter().enumerate().map(|(b, &(m, se))| {
                PathElement::new(
                    vec![(mid(b), m - 2.0 * se), (mid(b), m + 2.0 * se)],
                    colour.stroke_width(2),
                )
            }))?;
            chart.draw_series(
                est.iter()
                    .enumerate()
                    .map(|(b, &(m, _))| Circle::new((mid(b), m), 3, colour.filled())),
            )?;
        }
        common::legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both estimators against the closed form, bin by bin, for a forward (g = 0.7) and a
    /// backward (g = −0.3) phase function: 2 × 2 × 20 comparisons at a family-wise 1 %
    /// (Šidák: each at 1 − 0.99^(1/80) = 1.26·10⁻⁴, |z| ≤ 3.83), 2·10⁶ photons each. Every
    /// standard error is ≤ 1 % of its bin or of the bins' mean, whichever is larger
    /// (asserted: a bias of 5 % of that is then ≥ 5 standard errors; the grazing bins hold
    /// ~1 % of the light and would need 100× the photons to be held to their own value).
    /// What it catches:
    /// the phase function sampled about −z (the backward lobe for the forward one: −18 % in
    /// the second bin of g = 0.7, 8 standard errors; checked), a free-flight density that is not the
    /// one restricted to the slab (a weight without `1 − e^{−σt d}`: −37 %), uniform
    /// directions without the `4π`.
    /// The base seed: `PATHMATH_TEST_SEED` when set (a seed sweep), 11 otherwise.
    fn seed() -> u64 {
        std::env::var("PATHMATH_TEST_SEED")
            .ok()
            .and_then(|s| s.trim().parse().ok())
            .unwrap_or(11)
    }

    #[test]
    fn both_estimators_match_the_closed_form_in_every_bin() {
        let slab = Slab {
            sigma_t: 1.0,
            sigma_s: 0.8,
            depth: 1.0,
        };
        let z_max = 3.83;
        for (k, g) in [0.7f32, -0.3].into_iter().enumerate() {
            let phase = HenyeyGreenstein::new(g).unwrap();
            let exact = slab.binned(&phase, 20);
            for (j, directions) in [Directions::Phase, Directions::Uniform]
                .into_iter()
                .enumerate()
            {
                let (e, _) = simulate(
                    slab,
                    &phase,
                    directions,
                    20,
                    2_000_000,
                    seed() * 1000 + 10 * k as u64 + j as u64,
                );
                let scale = exact.iter().sum::<f64>() / exact.len() as f64;
                for (b, (&(m, se), &x)) in e.iter().zip(&exact).enumerate() {
                    assert!(
                        m.is_finite() && se.is_finite() && se <= 0.01 * x.max(scale),
                        "g = {g}, {directions:?}, bin {b}: {m} ± {se} cannot resolve 5 % of {}",
                        x.max(scale)
                    );
                    assert!(
                        ((m - x) / se).abs() <= z_max,
                        "g = {g}, {directions:?}, bin {b}: {m} ± {se} against the closed form {x}"
                    );
                }
            }
        }
    }
}
