//! Craig-Bampton reduction of a beam substructure (seed 001 ch. 2.2,
//! eq. 2.3-2.11): interface (master) unknowns `u_m` kept, interior (slave)
//! unknowns `u_s = G_sm u_m + Phi_s y`, with the static constraint modes
//! `G_sm = -K_ss^-1 K_sm` and the lowest fixed-interface normal modes `Phi_s`
//! (`K_ss phi = omega^2 M_ss phi`, mass normalised). The transformation
//! `T = [I 0; G_sm Phi_s]` gives `K^ = T^T K T` and `M^ = T^T M T` (eq. 2.11).
//!
//! Reduced coordinates are ordered: the six unknowns of each interface node
//! in the order of [`Substructure::interface`], then the modal coordinates.

use nalgebra::{DMatrix, DVector};

use super::error::ReducedError;
use super::generalized_eigen::lowest_eigenpairs;
use super::substructure::{BuiltBeams, Substructure};

/// The reduced matrices of one substructure and the map back to its nodes.
#[derive(Clone, Debug)]
pub struct CraigBampton {
    pub(crate) substructure: Substructure,
    pub(crate) beams: BuiltBeams,
    transformation: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    mass: DMatrix<f64>,
    omega_sq: Vec<f64>,
}

impl CraigBampton {
    /// Reduces `substructure` to its interface unknowns plus `modes`
    /// fixed-interface modes.
    pub fn new(substructure: Substructure, modes: usize) -> Result<Self, ReducedError> {
        let beams = substructure.build()?;
        let n = substructure.dofs();
        let (k, m) = beams.linear_matrices(n);
        let mut is_master = vec![false; n];
        let mut master = Vec::new();
        for &node in &substructure.interface {
            for d in 0..6 {
                is_master[6 * node + d] = true;
                master.push(6 * node + d);
            }
        }
        let slave: Vec<usize> = (0..n).filter(|&i| !is_master[i]).collect();
        let (nm, ns) = (master.len(), slave.len());
        let pick = |a: &DMatrix<f64>, rows: &[usize], cols: &[usize]| {
            DMatrix::from_fn(rows.len(), cols.len(), |i, j| a[(rows[i], cols[j])])
        };
        let k_ss = pick(&k, &slave, &slave);
        let k_sm = pick(&k, &slave, &master);
        let m_ss = pick(&m, &slave, &slave);
        let not_held = || ReducedError::NotHeldByInterface {
            body: substructure.name.clone(),
        };
        let (g_sm, phi, omega_sq) = if ns == 0 {
            (DMatrix::zeros(0, nm), DMatrix::zeros(0, 0), Vec::new())
        } else {
            let chol = ((&k_ss + k_ss.transpose()) * 0.5).cholesky().ok_or_else(not_held)?;
            let g_sm = -chol.solve(&k_sm);
            let eig = lowest_eigenpairs(&k_ss, &m_ss, modes).ok_or_else(not_held)?;
            (g_sm, eig.vectors, eig.omega_sq)
        };
        if omega_sq.len() < modes {
            return Err(ReducedError::TooManyModes {
                body: substructure.name.clone(),
                requested: modes,
                available: omega_sq.len(),
            });
        }
        let nr = nm + modes;
        let mut t = DMatrix::zeros(n, nr);
        for (c, &i) in master.iter().enumerate() {
            t[(i, c)] = 1.0;
        }
        for (r, &i) in slave.iter().enumerate() {
            for c in 0..nm {
                t[(i, c)] = g_sm[(r, c)];
            }
            for q in 0..modes {
                t[(i, nm + q)] = phi[(r, q)];
            }
        }
        let stiffness = sym(&(t.transpose() * &k * &t));
        let mass = sym(&(t.transpose() * &m * &t));
        Ok(Self {
            substructure,
            beams,
            transformation: t,
            stiffness,
            mass,
            omega_sq,
        })
    }

    /// The substructure that was reduced.
    pub fn substructure(&self) -> &Substructure {
        &self.substructure
    }

    /// Number of fixed-interface modes kept.
    pub fn modes(&self) -> usize {
        self.omega_sq.len()
    }

    /// Number of interface nodes.
    pub fn interface_nodes(&self) -> usize {
        self.substructure.interface.len()
    }

    /// Number of reduced coordinates, `6 * interface nodes + modes`.
    pub fn len(&self) -> usize {
        self.stiffness.nrows()
    }

    /// True when nothing is kept (never for a valid reduction).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `T` of eq. 2.10: substructure nodal unknowns from reduced coordinates.
    pub fn transformation(&self) -> &DMatrix<f64> {
        &self.transformation
    }

    /// Reduced stiffness `T^T K T`.
    pub fn stiffness(&self) -> &DMatrix<f64> {
        &self.stiffness
    }

    /// Reduced mass `T^T M T`.
    pub fn mass(&self) -> &DMatrix<f64> {
        &self.mass
    }

    /// Fixed-interface natural frequencies of the kept modes, rad/s, ascending.
    pub fn fixed_interface_frequencies(&self) -> Vec<f64> {
        self.omega_sq.iter().map(|w| w.sqrt()).collect()
    }

    /// Substructure nodal displacements (all `6 * nodes`) from reduced coordinates (eq. 2.9).
    pub fn expand(&self, reduced: &DVector<f64>) -> DVector<f64> {
        &self.transformation * reduced
    }
}

fn sym(a: &DMatrix<f64>) -> DMatrix<f64> {
    (a + a.transpose()) * 0.5
}
