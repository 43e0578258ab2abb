//! Where a study's body comes from: a sample file (`--sample`), or one packed on the fly
//! (`--particles`, `--pack-seed`), with the DEM parameters (`--preset`, `--params`):
//! [`SampleSpec`], what the shared flags of `cli/args.rs` map to.

use super::error::{Because, Result};
use crate::dem::params::{DemParams, Preset};
use crate::dem::solid::pack::{pack_sample, PackParams};
use crate::dem::solid::sample::Sample;
use crate::error::InputError;
use std::path::PathBuf;

/// Where the body comes from and its DEM parameters.
#[derive(Debug, Clone, Default)]
pub struct SampleSpec {
    /// A sample file written by `attrition dem pack` (`sample.json`).
    pub sample: Option<PathBuf>,
    /// Else: pack a sample of this many spheres with the `dem pack` defaults.
    pub particles: Option<i64>,
    /// Seed of the packing.
    pub pack_seed: u64,
    /// Named starting parameters (`--preset`).
    pub preset: Option<String>,
    /// A DEM parameter file over the preset (`--params`).
    pub params: Option<PathBuf>,
}

impl SampleSpec {
    /// The resolved DEM parameters (preset + file), validated; cheap, before any output.
    pub fn dem_params(&self) -> Result<DemParams> {
        let preset = self
            .preset
            .as_deref()
            .map(|n| Preset::from_name("--preset", n))
            .transpose()?;
        match &self.params {
            Some(p) => {
                let text = std::fs::read_to_string(p)
                    .because(|| format!("cannot read --params {}", p.display()))?;
                DemParams::resolve(preset, Some(&text))
                    .because(|| format!("in --params {}", p.display()))
            }
            None => Ok(DemParams::resolve(preset, None)?),
        }
    }

    /// Checks `--particles` (when the body is packed on the fly) without packing.
    pub fn check_particles(&self) -> Result<(), InputError> {
        match self.particles {
            Some(n) if self.sample.is_none() => self.pack_params(n).map(|_| ()),
            _ => Ok(()),
        }
    }

    fn pack_params(&self, n: i64) -> Result<PackParams, InputError> {
        let p = PackParams {
            particles: crate::dem::solid::pack::check_particles(n)?,
            seed: self.pack_seed,
            ..PackParams::default()
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks the flags that need no work (before anything else runs).
    pub fn check(&self) -> Result<(), InputError> {
        match (&self.sample, self.particles) {
            (None, None) => Err(InputError::new(
                "--sample",
                "(none)",
                "give a sample file with --sample FILE or pack one with --particles N",
            )),
            (None, Some(n)) => {
                self.pack_params(n)?;
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// Where the sample comes from, as its records say it (checked by [`Self::check`]).
    pub fn describe(&self) -> String {
        match (&self.sample, self.particles) {
            (Some(p), _) => format!("file {}", p.display()),
            (None, Some(n)) => format!(
                "packed on the fly: {n} particles, dem pack defaults, seed {}",
                self.pack_seed
            ),
            (None, None) => "(none)".into(),
        }
    }

    /// The sample and a description of where it came from ([`Self::describe`]).
    pub fn load(&self) -> Result<(Sample, String)> {
        self.check()?;
        match (&self.sample, self.particles) {
            (Some(p), _) => Ok((Sample::read(p)?, self.describe())),
            (None, Some(n)) => {
                let pp = self.pack_params(n)?;
                let (s, _) = pack_sample(&pp).because(|| "cannot pack the sample".into())?;
                Ok((s, self.describe()))
            }
            (None, None) => unreachable!("checked above"),
        }
    }
}
