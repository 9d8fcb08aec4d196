//! The hash-consing store behind [`Symbol`], [`Monomial`] and [`Harmonic`].
//!
//! Every distinct symbol name, monomial (sorted exponent vector) and harmonic
//! (canonical integer vector over the joint angles) is stored once and named by a
//! `u32` handle. Series terms therefore hold three small `Copy` handles; equality of
//! handles is equality of content, and products of monomials and sums of harmonics
//! are memoized, so repeated subterms of a derivation share storage.
//!
//! The tables hash with `rustc-hash`'s Fx hash: keys are small integers and short integer
//! vectors made by the engine itself (no untrusted input, so no need for SipHash's
//! resistance to collision attacks), and hashing was an eighth of a 16-link derivation.
//!
//! The store is process-global (behind a mutex) so that expressions can be combined
//! with ordinary operators and moved between threads. Entries are never freed: a
//! derivation's vocabulary is small and bounded.

use rustc_hash::FxHashMap as HashMap;
use std::sync::{Arc, Mutex, MutexGuard, OnceLock};

/// Interned content: a bijection between values and dense `u32` ids.
pub(crate) struct Interner<T> {
    ids: HashMap<Arc<T>, u32>,
    items: Vec<Arc<T>>,
}

impl<T: std::hash::Hash + Eq> Interner<T> {
    fn new() -> Self {
        Interner {
            ids: HashMap::default(),
            items: Vec::new(),
        }
    }

    pub(crate) fn intern(&mut self, value: T) -> u32 {
        if let Some(&id) = self.ids.get(&value) {
            return id;
        }
        let id = u32::try_from(self.items.len())
            .expect("symbolic store exhausted (over 4 billion entries)");
        let arc = Arc::new(value);
        self.items.push(arc.clone());
        self.ids.insert(arc, id);
        id
    }

    pub(crate) fn get(&self, id: u32) -> &Arc<T> {
        &self.items[id as usize]
    }

    /// Number of interned values (ids are `0..len`).
    pub(crate) fn len(&self) -> usize {
        self.items.len()
    }
}

/// All interned tables plus memo caches for the two hot binary operations.
pub(crate) struct Store {
    pub(crate) symbols: Interner<String>,
    /// Sorted by symbol id, exponents > 0.
    pub(crate) monomials: Interner<Vec<(u32, u32)>>,
    /// Canonical: trailing zeros trimmed, last entry positive (or empty = zero vector).
    pub(crate) harmonics: Interner<Vec<i32>>,
    pub(crate) mono_products: HashMap<(u32, u32), u32>,
    pub(crate) harmonic_sums: HashMap<(u32, u32, i32), (u32, i32)>,
}

impl Store {
    fn new() -> Self {
        let mut s = Store {
            symbols: Interner::new(),
            monomials: Interner::new(),
            harmonics: Interner::new(),
            mono_products: HashMap::default(),
            harmonic_sums: HashMap::default(),
        };
        // id 0 is the unit monomial and the zero harmonic.
        s.monomials.intern(Vec::new());
        s.harmonics.intern(Vec::new());
        s
    }

    /// Product of two interned monomials, memoized.
    pub(crate) fn mono_mul(&mut self, a: u32, b: u32) -> u32 {
        if a == 0 {
            return b;
        }
        if b == 0 {
            return a;
        }
        let key = if a <= b { (a, b) } else { (b, a) };
        if let Some(&r) = self.mono_products.get(&key) {
            return r;
        }
        let (x, y) = (self.monomials.get(a).clone(), self.monomials.get(b).clone());
        let mut out = Vec::with_capacity(x.len() + y.len());
        let (mut i, mut j) = (0, 0);
        while i < x.len() || j < y.len() {
            if j == y.len() || (i < x.len() && x[i].0 < y[j].0) {
                out.push(x[i]);
                i += 1;
            } else if i == x.len() || y[j].0 < x[i].0 {
                out.push(y[j]);
                j += 1;
            } else {
                out.push((x[i].0, x[i].1 + y[j].1));
                i += 1;
                j += 1;
            }
        }
        let r = self.monomials.intern(out);
        self.mono_products.insert(key, r);
        r
    }

    /// Canonicalizes an integer vector: returns (harmonic id, sign) with sign = −1 when
    /// the vector was negated to make its last non-zero entry positive.
    pub(crate) fn canonical_harmonic(&mut self, mut k: Vec<i32>) -> (u32, i32) {
        while k.last() == Some(&0) {
            k.pop();
        }
        let mut sign = 1;
        if let Some(&last) = k.last()
            && last < 0
        {
            sign = -1;
            for v in &mut k {
                *v = -*v;
            }
        }
        (self.harmonics.intern(k), sign)
    }

    /// `a + s·b` for harmonics a, b and s = ±1, canonicalized.
    pub(crate) fn harmonic_combine(&mut self, a: u32, b: u32, s: i32) -> (u32, i32) {
        if let Some(&r) = self.harmonic_sums.get(&(a, b, s)) {
            return r;
        }
        let r = self.harmonic_combine_uncached(a, b, s);
        self.harmonic_sums.insert((a, b, s), r);
        r
    }

    fn harmonic_combine_uncached(&mut self, a: u32, b: u32, s: i32) -> (u32, i32) {
        let (x, y) = (self.harmonics.get(a).clone(), self.harmonics.get(b).clone());
        let n = x.len().max(y.len());
        let k: Vec<i32> = (0..n)
            .map(|i| x.get(i).copied().unwrap_or(0) + s * y.get(i).copied().unwrap_or(0))
            .collect();
        self.canonical_harmonic(k)
    }
}

static STORE: OnceLock<Mutex<Store>> = OnceLock::new();

/// Locks the global store. Poisoning cannot leave the tables inconsistent (every
/// mutation is a single insert), so a poisoned lock is recovered.
pub(crate) fn store() -> MutexGuard<'static, Store> {
    STORE
        .get_or_init(|| Mutex::new(Store::new()))
        .lock()
        .unwrap_or_else(|e| e.into_inner())
}
