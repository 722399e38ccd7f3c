//! Sparse LU of the unsymmetric iteration matrix (faer): the symbolic
//! analysis (fill-reducing column order, elimination structure) is done once
//! per pattern; the numeric factorisation is repeated in place, reusing its
//! storage and scratch memory.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::LuError;
use faer::sparse::linalg::lu::{LuRef, NumericLu, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par};

/// Why a factorisation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum LuFailure {
    /// No usable pivot in this (permuted) column, or a zero or non-finite pivot.
    Singular(String),
    /// The library refused (memory).
    Library(String),
}

/// Symbolic analysis once, numeric factorisations many times.
pub struct SparseLu {
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    factor_scratch: MemBuffer,
    solve_scratch: MemBuffer,
    factored: bool,
}

impl std::fmt::Debug for SparseLu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SparseLu")
            .field("n", &self.symbolic.nrows())
            .field("factored", &self.factored)
            .finish()
    }
}

impl SparseLu {
    /// The symbolic analysis of a pattern.
    pub fn new(pattern: &SymbolicSparseColMat<usize>) -> Result<Self, LuFailure> {
        let symbolic = factorize_symbolic_lu(pattern.as_ref(), Default::default())
            .map_err(|e| LuFailure::Library(format!("{e:?}")))?;
        let factor_scratch =
            MemBuffer::try_new(symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()))
                .map_err(|e| LuFailure::Library(format!("{e:?}")))?;
        let solve_scratch = MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq))
            .map_err(|e| LuFailure::Library(format!("{e:?}")))?;
        Ok(Self {
            symbolic,
            numeric: NumericLu::new(),
            factor_scratch,
            solve_scratch,
            factored: false,
        })
    }

    /// Numeric factorisation of a matrix with the analysed pattern.
    pub fn factorize(&mut self, matrix: SparseColMatRef<'_, usize, f64>) -> Result<(), LuFailure> {
        self.factored = false;
        if let Some(k) = matrix.val().iter().position(|x| !x.is_finite()) {
            return Err(LuFailure::Singular(format!("matrix entry {k} is not finite")));
        }
        let stack = MemStack::new(&mut self.factor_scratch);
        match self
            .symbolic
            .factorize_numeric_lu(&mut self.numeric, matrix, Par::Seq, stack, Default::default())
        {
            Ok(_) => {
                self.factored = true;
                Ok(())
            }
            Err(LuError::SymbolicSingular { index }) => {
                Err(LuFailure::Singular(format!("no pivot in eliminated column {index}")))
            }
            Err(LuError::Generic(e)) => Err(LuFailure::Library(format!("{e:?}"))),
        }
    }

    /// True after a successful [`SparseLu::factorize`].
    pub fn is_factored(&self) -> bool {
        self.factored
    }

    /// Solves `A x = b` in place with the last factorisation. Returns false
    /// (leaving `rhs` unspecified) when there is none or the result is not
    /// finite (a numerically zero pivot).
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) -> bool {
        if !self.factored {
            return false;
        }
        let n = rhs.len();
        let lu = LuRef::new_unchecked(&self.symbolic, &self.numeric);
        let stack = MemStack::new(&mut self.solve_scratch);
        lu.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            stack,
        );
        rhs.iter().all(|x| x.is_finite())
    }
}
