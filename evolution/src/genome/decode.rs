//! Decoding a genome into the controller's phenotype description.

use std::collections::HashMap;

use controller::{ArchitectureSpec, CouplingSpec, FieldSpec};

use crate::genome::error::GenomeError;
use crate::genome::Genome;

impl Genome {
    /// The phenotype: every field in genome order, then the enabled couplings in genome order,
    /// with endpoints turned from field ids into field indices.
    ///
    /// A validated genome decodes completely. In an unvalidated one, a coupling whose endpoint
    /// is not a field is left out (there is nothing to connect); use
    /// [`Genome::checked_architecture`] to be told instead.
    pub fn architecture(&self) -> ArchitectureSpec {
        let mut index: HashMap<u32, usize> = HashMap::with_capacity(self.fields.len());
        for (i, f) in self.fields.iter().enumerate() {
            // The first field wins, as in `Genome::field`.
            index.entry(f.id).or_insert(i);
        }
        let fields = self
            .fields
            .iter()
            .map(|f| FieldSpec {
                id: f.id,
                tau: f.tau,
                h: f.h,
                beta: f.beta,
                kernel: f.kernel,
            })
            .collect();
        let couplings = self
            .enabled_couplings()
            .filter_map(|c| {
                let (source, target) = (*index.get(&c.source)?, *index.get(&c.target)?);
                Some(CouplingSpec {
                    source,
                    target,
                    kernel: c.kernel,
                })
            })
            .collect();
        ArchitectureSpec { fields, couplings }
    }

    /// Validates the genome, then decodes it.
    pub fn checked_architecture(&self) -> Result<ArchitectureSpec, GenomeError> {
        self.validate().map_err(|problems| GenomeError::Invalid {
            origin: "<genome in memory>".to_string(),
            problems,
        })?;
        Ok(self.architecture())
    }
}
