//! `attrition figures`: every PNG under `figures/` redrawn from the CSV and JSON committed in
//! `validation/`, without simulating.
//!
//! One [`Job`] per figure (or per group of figures drawn from one study): the data it reads,
//! the study that wrote them, and the drawing function — the library's
//! [`attrition::figures`] for the studies, the CLI's own drawing code for the phase diagrams
//! (`dem phases --replot`), the scaling laws (`analyze --replot`: from the recorded
//! `scaling.json` and `sequences.csv`), the sequences and the comparator (from the recorded
//! `compare.csv` and `compare_summary.json`); nothing is analysed or compared again. Each
//! figure is written atomically.

use anyhow::{bail, Context, Result};
use attrition::figures::{dem_material, dem_onset, dem_va, dem_work_precision};
use attrition::io::read_csv;
use clap::Args;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of `attrition figures`.
#[derive(Debug, Args)]
#[command(mut_arg("out", |a| a.help("Where the PNGs go (default: ROOT/figures)")))]
pub struct FiguresArgs {
    /// The repository's root: where `validation/` is read from.
    #[arg(long, default_value = ".")]
    pub root: PathBuf,
    #[command(flatten)]
    pub out: super::args::OutBeside,
    /// Draw only the figures whose name contains one of these (comma separated), e.g.
    /// `csf_,compare`; the figures of one study are drawn together (`--only csf_mu_star`
    /// draws the five CSF figures).
    #[arg(long, value_delimiter = ',')]
    pub only: Option<Vec<String>>,
    /// List the figures, their data and the study that made the data; draw nothing.
    #[arg(long)]
    pub list: bool,
    /// Also write OUT/GALLERY.md: every figure with the command that redraws it, the study
    /// that wrote its data and the wall time of the drawing.
    #[arg(long)]
    pub gallery: bool,
}

/// Draws into the figures directory (the second argument), reading under the root (the
/// first); returns the files written.
type Draw = fn(&Path, &Path) -> Result<Vec<PathBuf>>;

/// One figure (or the figures of one study) and where its data come from.
struct Job {
    /// File names under `figures/`.
    figures: &'static [&'static str],
    /// The committed data it is drawn from (relative to the root).
    data: &'static str,
    /// The study that wrote the data (a command or script, from the root).
    study: &'static str,
    draw: Draw,
}

fn lib(r: attrition::figures::Drawn) -> Result<Vec<PathBuf>> {
    Ok(r?)
}

/// The phase diagram of the `dem phases` directory `dir` as `figures/phases_name` (and, if
/// `fragments_name` is given, its fragment histogram).
fn phases(
    root: &Path,
    fig: &Path,
    dir: &str,
    phases_name: &str,
    fragments_name: Option<&str>,
) -> Result<Vec<PathBuf>> {
    let tmp = tempfile::tempdir_in(fig)?;
    let frag = fragments_name.map_or(tmp.path().join("fragments.png"), |n| fig.join(n));
    let out = attrition::studies::phases::draw(&root.join(dir), &fig.join(phases_name), &frag)?;
    Ok(out
        .into_iter()
        .filter(|p| !p.starts_with(tmp.path()))
        .collect())
}

/// The 400-impact study of the default model (issue 22: `compressed_bending = "offset"`,
/// `residue = "healed"`) and the phase diagram of its sample.
const SWEEP_N2000: &str = "validation/dem/sequences/n2000_offset_healed/run";
const PHASES_N2000: &str = "validation/dem/onset/offset/phases/n2000";
/// The comparison of that study with the flows.
const COMPARE_N2000: &str = "validation/compare/n2000_offset_healed";
/// The same study on the model before issue 22 (compressed beams break by bending, damaged
/// residue): Sternberg's exponential at every speed, kept beside the default for contrast.
const SWEEP_N2000_BREAKS: &str = "validation/dem/sequences/n2000/run";
const PHASES_N2000_BREAKS: &str = "validation/dem/phases/defaults/n2000_pack1/run";

/// The scaling figures of the default's 400-impact study, drawn from its records (its
/// `sequences.csv` and the `scaling.json` that `attrition analyze` wrote there).
fn analyze_n2000(root: &Path, fig: &Path) -> Result<Vec<PathBuf>> {
    let png = attrition::studies::analyze::ScalingPngs {
        mass: fig.join("dem_scaling_mass_n2000.png"),
        shape: fig.join("dem_scaling_shape_n2000.png"),
        asymptote: fig.join("dem_scaling_asymptote_n2000.png"),
        shape_mu: fig.join("dem_scaling_shape_mu_n2000.png"),
    };
    let sweep = root.join(SWEEP_N2000);
    attrition::studies::analyze::draw_recorded(&sweep, &sweep.join("scaling.json"), &png)?;
    Ok(vec![png.mass, png.shape, png.asymptote, png.shape_mu])
}

fn sequences(
    root: &Path,
    fig: &Path,
    sweep: &str,
    name: &str,
    model: &str,
) -> Result<Vec<PathBuf>> {
    let rows: Vec<attrition::dem::sequence::SequenceRow> =
        read_csv(&root.join(sweep).join("sequences.csv"))?;
    let particles = rows.first().map_or(0, |r| r.particles);
    let png = fig.join(name);
    attrition::studies::sequence::plot_sequences(
        &rows,
        &format!("N = {particles}, {model}"),
        &png,
    )?;
    Ok(vec![png])
}

/// The comparison of the default's 400-impact study with the committed flow runs (their
/// default scenes), drawn from its record (`validation/compare/n2000_offset_healed`,
/// written by `validation/compare/run.sh`: `compare --dem …/n2000_offset_healed/run --csf
/// validation/compare/n2000/csf --gcf validation/compare/n2000/gcf --fit`).
fn compare_n2000(root: &Path, fig: &Path) -> Result<Vec<PathBuf>> {
    let png = fig.join("compare_n2000.png");
    attrition::compare::Comparison::draw_recorded(&root.join(COMPARE_N2000), root, &png)?;
    Ok(vec![png])
}

/// The sample figure of the 12,000-particle packing (`dem check --figures` on it; the sample
/// itself is not committed, its profile and beam counts are).
fn sample_profile(root: &Path, fig: &Path) -> Result<Vec<PathBuf>> {
    let d = root.join("validation/dem/sample");
    let rows: Vec<dem_material::ProfileRow> = read_csv(&d.join("profile_n12000.csv"))?;
    let hist: Vec<dem_material::BeamCountRow> = read_csv(&d.join("beam_counts_n12000.csv"))?;
    #[derive(serde::Deserialize)]
    struct Size {
        case: String,
        solid_fraction: f64,
    }
    let sizes: Vec<Size> = read_csv(&d.join("sizes.csv"))?;
    let Some(nominal) = sizes.iter().find(|s| s.case == "N=12000") else {
        bail!("{}: no row N=12000", d.join("sizes.csv").display());
    };
    let png = fig.join("dem_sample_profile.png");
    Ok(dem_material::draw_sample(
        &rows,
        &hist,
        12000,
        nominal.solid_fraction,
        &png,
    )?)
}

/// Every figure under `figures/`.
const JOBS: &[Job] = &[
    Job {
        figures: &[
            "csf_b_over_a.png",
            "csf_mu_star.png",
            "csf_flat_delta.png",
            "csf_work_precision.png",
            "csf_stability.png",
        ],
        data: "validation/csf/*.csv",
        study: "validation/csf/run.sh",
        draw: |r, f| lib(attrition::figures::csf::draw(&r.join("validation/csf"), f)),
    },
    Job {
        figures: &[
            "gcf_convergence.png",
            "gcf_work_precision.png",
            "gcf_stability.png",
        ],
        data: "validation/gcf/{convergence,caps,stability}.csv",
        study: "validation/gcf/run_study.sh; run_caps.sh; cargo run --release --example gcf_study -- stability",
        draw: |r, f| lib(attrition::figures::gcf::draw(&r.join("validation/gcf"), f)),
    },
    Job {
        figures: &["dem_calibration.png"],
        data: "validation/dem/calibration/{sweep,tall}.csv",
        study: "validation/dem/calibration/run.sh",
        draw: |r, f| {
            lib(dem_material::draw_calibration(
                &r.join("validation/dem/calibration"),
                &f.join("dem_calibration.png"),
            ))
        },
    },
    Job {
        figures: &["dem_stress_strain.png"],
        data: "validation/dem/calibration/curves/*.csv",
        study: "validation/dem/calibration/run.sh presets",
        draw: |r, f| {
            lib(dem_material::draw_stress_strain(
                &r.join("validation/dem/calibration/curves"),
                &f.join("dem_stress_strain.png"),
            ))
        },
    },
    Job {
        figures: &["dem_stress_strain_random2000.png"],
        data: "validation/dem/compress_random2000/{compress.csv,compress_summary.json}",
        study: "attrition dem compress --sample SAMPLE (validation/dem/RESULTS.md §6)",
        draw: |r, f| {
            lib(dem_material::draw_compress_dir(
                &r.join("validation/dem/compress_random2000"),
                &f.join("dem_stress_strain_random2000.png"),
            ))
        },
    },
    Job {
        figures: &["dem_sample_profile.png"],
        data: "validation/dem/sample/{profile,beam_counts}_n12000.csv, sizes.csv",
        study: "validation/dem/sample/run.sh",
        draw: sample_profile,
    },
    Job {
        figures: &["dem_onset.png"],
        data: "validation/dem/onset/*/{onset_summary.json,first_crack_n*.csv,sequences/sequences.csv}",
        study: "validation/dem/onset/run.sh VARIANT; validation/dem/onset/first_crack.sh",
        draw: |r, f| {
            lib(dem_onset::draw(
                &r.join("validation/dem/onset"),
                &f.join("dem_onset.png"),
            ))
        },
    },
    Job {
        figures: &["dem_va_onsets.png"],
        data: "validation/dem/va/va_summary.json, out/{onsets,scan}_*.csv",
        study: "validation/dem/va/run.sh",
        draw: |r, f| {
            lib(dem_va::draw(
                &r.join("validation/dem/va/out"),
                &f.join("dem_va_onsets.png"),
            ))
        },
    },
    Job {
        figures: &["dem_phases_n2000.png"],
        data: "validation/dem/onset/offset/phases/n2000",
        study: "validation/dem/onset/run.sh offset",
        draw: |r, f| phases(r, f, PHASES_N2000, "dem_phases_n2000.png", None),
    },
    Job {
        figures: &["dem_phases_n2000_breaks.png"],
        data: "validation/dem/phases/defaults/n2000_pack1/run",
        study: "validation/dem/phases/run_defaults.sh n2000 (the model before issue 22)",
        draw: |r, f| phases(r, f, PHASES_N2000_BREAKS, "dem_phases_n2000_breaks.png", None),
    },
    Job {
        figures: &["dem_phases_n12000.png", "dem_fragments_n12000.png"],
        data: "validation/dem/onset/offset/phases/n12000",
        study: "SIZES=\"300 1000 2000 12000\" validation/dem/onset/run.sh offset",
        draw: |r, f| {
            phases(
                r,
                f,
                "validation/dem/onset/offset/phases/n12000",
                "dem_phases_n12000.png",
                Some("dem_fragments_n12000.png"),
            )
        },
    },
    Job {
        figures: &["dem_phases_n12000_breaks.png", "dem_fragments_n12000_breaks.png"],
        data: "validation/dem/phases/defaults/n12000/run",
        study: "validation/dem/phases/run_defaults.sh n12000 (the model before issue 22)",
        draw: |r, f| {
            phases(
                r,
                f,
                "validation/dem/phases/defaults/n12000/run",
                "dem_phases_n12000_breaks.png",
                Some("dem_fragments_n12000_breaks.png"),
            )
        },
    },
    Job {
        figures: &["dem_phases_n2000_table1beams_literal.png"],
        data: "validation/dem/phases/{phases.csv,phases_summary.json}",
        study: "validation/dem/phases/run.sh (before the paper preset; RESULTS.md §1)",
        draw: |r, f| {
            phases(
                r,
                f,
                "validation/dem/phases",
                "dem_phases_n2000_table1beams_literal.png",
                None,
            )
        },
    },
    Job {
        figures: &["dem_phases_n12000_table1beams_literal.png"],
        data: "validation/dem/phases/n12000/run",
        study: "validation/dem/phases/run_n12000.sh (before the paper preset)",
        draw: |r, f| {
            phases(
                r,
                f,
                "validation/dem/phases/n12000/run",
                "dem_phases_n12000_table1beams_literal.png",
                None,
            )
        },
    },
    Job {
        figures: &["dem_phases_n2000_tension.png"],
        data: "validation/dem/phases/n2000_tension/run",
        study: "validation/dem/phases/run.sh",
        draw: |r, f| {
            phases(
                r,
                f,
                "validation/dem/phases/n2000_tension/run",
                "dem_phases_n2000_tension.png",
                None,
            )
        },
    },
    Job {
        figures: &["dem_phases_n12000_tension.png"],
        data: "validation/dem/phases/n12000_tension/run",
        study: "validation/dem/phases/run_n12000.sh",
        draw: |r, f| {
            phases(
                r,
                f,
                "validation/dem/phases/n12000_tension/run",
                "dem_phases_n12000_tension.png",
                None,
            )
        },
    },
    Job {
        figures: &["dem_sequences_n2000.png"],
        data: "validation/dem/sequences/n2000_offset_healed/run/sequences.csv",
        study: "validation/dem/sequences/run.sh n2000_offset_healed",
        draw: |r, f| {
            sequences(
                r,
                f,
                SWEEP_N2000,
                "dem_sequences_n2000.png",
                "default (offset, healed)",
            )
        },
    },
    Job {
        figures: &["dem_sequences_n2000_breaks.png"],
        data: "validation/dem/sequences/n2000/run/sequences.csv",
        study: "validation/dem/sequences/run.sh n2000 (the model before issue 22)",
        draw: |r, f| {
            sequences(
                r,
                f,
                SWEEP_N2000_BREAKS,
                "dem_sequences_n2000_breaks.png",
                "before issue 22 (breaks, damaged)",
            )
        },
    },
    Job {
        figures: &[
            "dem_scaling_mass_n2000.png",
            "dem_scaling_shape_n2000.png",
            "dem_scaling_asymptote_n2000.png",
            "dem_scaling_shape_mu_n2000.png",
        ],
        data: "validation/dem/sequences/n2000_offset_healed/run/{sequences.csv,scaling.json}",
        study: "validation/dem/sequences/run.sh n2000_offset_healed (then attrition analyze)",
        draw: analyze_n2000,
    },
    Job {
        figures: &["compare_n2000.png"],
        data: "validation/compare/n2000_offset_healed/{compare.csv,compare_summary.json}, its gcf run",
        study: "validation/compare/run.sh (its n2000_offset_healed comparison)",
        draw: compare_n2000,
    },
    Job {
        figures: &["dem_work_precision.png"],
        data: "validation/dem/work_precision/work_precision.csv",
        study: "cargo run --release --example dem_work_precision",
        draw: |r, f| {
            lib(dem_work_precision::draw_csv(
                &r.join("validation/dem/work_precision/work_precision.csv"),
                &f.join("dem_work_precision.png"),
            ))
        },
    },
];

/// One drawn job: its figures and the wall time it took.
struct Drawn {
    job: &'static Job,
    seconds: f64,
}

/// Runs `attrition figures`.
pub fn run(a: &FiguresArgs) -> Result<()> {
    let fig = a.out.dir.clone().unwrap_or_else(|| a.root.join("figures"));
    // `--only ""` (or `--only ,`) names no figure: refused, not read as "all of them".
    let only: Vec<String> = a.only.clone().unwrap_or_default();
    if a.only.is_some() && only.iter().all(|o| o.trim().is_empty()) {
        bail!(attrition::error::InputError::new(
            "--only",
            format!("'{}'", only.join(",")),
            "names no figure: give (parts of) figure names, e.g. --only csf_,compare; \
             `attrition figures --list` lists them, and without --only every figure is drawn"
        ));
    }
    if let Some(out) = &a.out.dir {
        if out.exists() && !out.is_dir() {
            bail!(attrition::error::InputError::new(
                "--out",
                out.display(),
                "is a file: give a directory for the PNGs (created if missing)"
            ));
        }
    }
    let only: Vec<&str> = only
        .iter()
        .map(|o| o.trim())
        .filter(|o| !o.is_empty())
        .collect();
    let chosen: Vec<&'static Job> = JOBS
        .iter()
        .filter(|j| only.is_empty() || j.figures.iter().any(|f| only.iter().any(|o| f.contains(o))))
        .collect();
    if chosen.is_empty() {
        let names: Vec<&str> = JOBS
            .iter()
            .flat_map(|j| j.figures.iter().copied())
            .collect();
        bail!(
            "--only {}: no figure matches; the figures are {}",
            only.join(","),
            names.join(", ")
        );
    }
    // The root is checked for --list too (issue 34: `--list --root <missing>` exited 0 where
    // `--gallery` refused the same root).
    if !a.root.join("validation").is_dir() {
        bail!(
            "--root {}: no validation/ directory there (run from the repository's root or give --root)",
            a.root.display()
        );
    }
    if a.list {
        for j in &chosen {
            println!(
                "{}\n    data:  {}\n    study: {}",
                j.figures.join(", "),
                j.data,
                j.study
            );
        }
        return Ok(());
    }
    std::fs::create_dir_all(&fig).with_context(|| format!("cannot create {}", fig.display()))?;
    let _lock = attrition::io::OutLock::acquire(&fig)?;
    let t_all = Instant::now();
    let mut drawn = Vec::new();
    for j in chosen {
        let t0 = Instant::now();
        let files = (j.draw)(&a.root, &fig)
            .with_context(|| format!("cannot draw {} from {}", j.figures.join(", "), j.data))?;
        let seconds = t0.elapsed().as_secs_f64();
        for f in &files {
            println!("{:>7.2} s  {}", seconds / files.len() as f64, f.display());
        }
        drawn.push(Drawn { job: j, seconds });
    }
    println!(
        "{} figures in {:.1} s",
        drawn.iter().map(|d| d.job.figures.len()).sum::<usize>(),
        t_all.elapsed().as_secs_f64()
    );
    if a.gallery {
        let path = fig.join("GALLERY.md");
        attrition::io::write_atomic(&path, gallery(&drawn).as_bytes())?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// `GALLERY.md`: each figure, the command that redraws it, the study behind it, the time.
fn gallery(drawn: &[Drawn]) -> String {
    let mut s = String::from(
        "# Figures\n\nEvery figure here is redrawn from the committed data by `attrition figures` \
         (all of them) or `attrition figures --only NAME`, without simulating. The time is the \
         wall time of the drawing (the studies themselves ran for minutes to days: see each \
         study's RESULTS.md).\n\n",
    );
    for d in drawn {
        for f in d.job.figures {
            let stem = f.trim_end_matches(".png");
            let time = match d.job.figures.len() {
                1 => format!("{:.2} s", d.seconds),
                n => format!("{:.2} s for the {n} figures of this study", d.seconds),
            };
            s.push_str(&format!(
                "## {stem}\n\n![{stem}]({f})\n\n- redraw: `attrition figures --only {stem}` ({time})\n- data: `{}`\n- study: `{}`\n\n",
                d.job.data, d.job.study
            ));
        }
    }
    s
}
