//! The planar N-link chain: its symbols, centroid positions and Jacobians.
//!
//! Joint angles q_1 … q_N are relative; the absolute angle of link i is
//! θ_i = q_1 + … + q_i (eq. 2.4). Joint 1 is fixed at the origin. The centroid of
//! link i is p_i = Σ_(j<i) L_j (cos θ_j, sin θ_j) + Lc_i (cos θ_i, sin θ_i).

use crate::atom::{Harmonic, Symbol};
use crate::matrix::Matrix;
use crate::rational::Rational;
use crate::series::Series;
use dynamics::Link;
use std::collections::HashMap;
use thiserror::Error;

/// Why a chain cannot be built.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum ChainError {
    /// A chain needs at least one link.
    #[error("a chain needs at least one link, got {0}")]
    NoLinks(usize),
    /// Link counts are capped where the harmonic bookkeeping stays meaningful.
    #[error("a chain of {0} links is beyond the supported maximum of {max}", max = Chain::MAX_LINKS)]
    TooManyLinks(usize),
}

/// Which joint angles the series are written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coordinates {
    /// Relative joint angles q_i (the thesis's coordinates); θ_i = q_1 + … + q_i.
    Relative,
    /// Absolute link angles θ_i as the independent angles (harmonic index i is θ_i);
    /// rates are then `w{i}` = θ̇_i and accelerations `wd{i}` = θ̈_i. This basis makes
    /// the inertia tensor a single harmonic per entry (docs/generator.md §2).
    Absolute,
}

/// The symbols of an N-link planar chain. Parameters (all SI when bound to numbers):
/// `m{i}` mass (kg), `Ic{i}` centroidal inertia about the vertical axis (kg·m²),
/// `L{i}` joint-to-joint length (m), `Lc{i}` centroid offset from joint i (m); state:
/// `qd{i}` joint rate (rad/s), `qdd{i}` joint acceleration (rad/s²). Indices are 1-based
/// in names and 0-based in the API.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// Link masses m_i.
    pub mass: Vec<Symbol>,
    /// Centroidal inertias Ic_i.
    pub inertia: Vec<Symbol>,
    /// Link lengths L_i.
    pub length: Vec<Symbol>,
    /// Centroid offsets Lc_i.
    pub centroid: Vec<Symbol>,
    /// Joint rates q̇_i.
    pub rate: Vec<Symbol>,
    /// Joint accelerations q̈_i.
    pub accel: Vec<Symbol>,
    /// The angle basis of every series derived from this chain.
    pub coordinates: Coordinates,
}

impl Chain {
    /// Largest supported link count.
    pub const MAX_LINKS: usize = 64;

    /// The symbolic chain of `n` links in relative joint angles.
    pub fn new(n: usize) -> Result<Chain, ChainError> {
        Self::with_coordinates(n, Coordinates::Relative)
    }

    /// The symbolic chain of `n` links in the given angle basis.
    pub fn with_coordinates(n: usize, coordinates: Coordinates) -> Result<Chain, ChainError> {
        if n == 0 {
            return Err(ChainError::NoLinks(n));
        }
        if n > Self::MAX_LINKS {
            return Err(ChainError::TooManyLinks(n));
        }
        let syms = |p: &str| {
            (1..=n)
                .map(|i| Symbol::new(&format!("{p}{i}")))
                .collect::<Vec<_>>()
        };
        let (rate, accel) = match coordinates {
            Coordinates::Relative => ("qd", "qdd"),
            Coordinates::Absolute => ("w", "wd"),
        };
        Ok(Chain {
            mass: syms("m"),
            inertia: syms("Ic"),
            length: syms("L"),
            centroid: syms("Lc"),
            rate: syms(rate),
            accel: syms(accel),
            coordinates,
        })
    }

    /// Number of links N.
    pub fn links(&self) -> usize {
        self.mass.len()
    }

    /// The absolute angle θ_i of link `i` (0-based) as a harmonic: q_1 + … + q_i in
    /// relative coordinates, the single angle θ_i in absolute ones.
    pub fn absolute_angle(&self, i: usize) -> Harmonic {
        match self.coordinates {
            Coordinates::Relative => Harmonic::span(0, i),
            Coordinates::Absolute => Harmonic::joint(i),
        }
    }

    /// The parameter symbols (not rates or accelerations).
    pub fn parameters(&self) -> Vec<Symbol> {
        [&self.mass, &self.inertia, &self.length, &self.centroid]
            .into_iter()
            .flatten()
            .copied()
            .collect()
    }

    /// Bindings of the parameter symbols to the numeric values of `links`
    /// (one entry per link, in order).
    pub fn bindings(&self, links: &[Link]) -> HashMap<Symbol, f64> {
        let mut b = HashMap::new();
        for (i, l) in links.iter().enumerate().take(self.links()) {
            b.insert(self.mass[i], l.mass);
            b.insert(self.inertia[i], l.inertia);
            b.insert(self.length[i], l.length);
            b.insert(self.centroid[i], l.centroid);
        }
        b
    }

    fn cos_abs(&self, i: usize) -> Series {
        Series::cos(&self.absolute_angle(i).coefficients())
    }

    fn sin_abs(&self, i: usize) -> Series {
        Series::sin(&self.absolute_angle(i).coefficients())
    }

    /// Lever of link `l` in the position of link `k`'s centroid: L_l for l < k, Lc_k for l = k.
    fn lever(&self, k: usize, l: usize) -> Series {
        Series::symbol(if l < k {
            self.length[l]
        } else {
            self.centroid[k]
        })
    }

    /// Position (x, y) of link `i`'s centroid, m.
    pub fn centroid_position(&self, i: usize) -> [Series; 2] {
        let mut x = Series::zero();
        let mut y = Series::zero();
        for l in 0..=i {
            let r = self.lever(i, l);
            x += &(&r * &self.cos_abs(l));
            y += &(&r * &self.sin_abs(l));
        }
        [x, y]
    }

    /// Linear Jacobian J_L(i) = ∂p_i/∂q of link `i`'s centroid, 2 × N (m/rad).
    pub fn linear_jacobian(&self, i: usize) -> Matrix<Series> {
        let n = self.links();
        // Relative: ∂θ_l/∂q_j = 1 for j ≤ l, so ∂p/∂q_j sums the lever terms of links
        // l ≥ j. Absolute: ∂θ_l/∂θ_j = δ_lj, one lever term per column.
        let mut columns: Vec<[Series; 2]> = vec![[Series::zero(), Series::zero()]; n];
        let mut acc = [Series::zero(), Series::zero()];
        for j in (0..n).rev() {
            if j <= i {
                let r = self.lever(i, j);
                let term = [-&(&r * &self.sin_abs(j)), &r * &self.cos_abs(j)];
                match self.coordinates {
                    Coordinates::Relative => {
                        acc[0] += &term[0];
                        acc[1] += &term[1];
                        columns[j] = acc.clone();
                    }
                    Coordinates::Absolute => columns[j] = term,
                }
            }
        }
        Matrix::from_fn(2, n, |r, j| columns[j][r].clone())
    }

    /// Angular Jacobian J_A(i): ∂θ_i/∂q_j — the row [1 … 1 0 … 0] with i+1 ones (0-based i)
    /// in relative coordinates, the unit row e_i in absolute ones.
    pub fn angular_jacobian(&self, i: usize) -> Vec<Rational> {
        let one = |j: usize| match self.coordinates {
            Coordinates::Relative => j <= i,
            Coordinates::Absolute => j == i,
        };
        (0..self.links())
            .map(|j| {
                if one(j) {
                    Rational::ONE
                } else {
                    Rational::ZERO
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_empty_and_oversized_chains() {
        assert_eq!(Chain::new(0), Err(ChainError::NoLinks(0)));
        assert!(matches!(Chain::new(65), Err(ChainError::TooManyLinks(65))));
    }

    #[test]
    fn jacobian_is_the_derivative_of_position() {
        for c in [
            Chain::new(3).unwrap(),
            Chain::with_coordinates(3, Coordinates::Absolute).unwrap(),
        ] {
            for i in 0..3 {
                let p = c.centroid_position(i);
                let j = c.linear_jacobian(i);
                for col in 0..3 {
                    for r in 0..2 {
                        assert_eq!(j[(r, col)], p[r].diff_angle(col), "J_L({i})[{r},{col}]");
                    }
                }
            }
        }
    }
}
