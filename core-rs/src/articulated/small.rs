//! Small dense matrices (at most 6 × 6, row-major in a fixed array): the blocks of Baraff's
//! tree-structured system. No allocation.

/// A matrix of at most 6 × 6, row-major with stride 6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blk {
    pub r: usize,
    pub c: usize,
    pub a: [f64; 36],
}

impl Blk {
    pub const fn zeros(r: usize, c: usize) -> Blk {
        Blk { r, c, a: [0.0; 36] }
    }
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.a[i * 6 + j]
    }
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, x: f64) {
        self.a[i * 6 + j] = x;
    }
    /// `self · b`.
    pub fn mul(&self, b: &Blk) -> Blk {
        debug_assert_eq!(self.c, b.r);
        let mut o = Blk::zeros(self.r, b.c);
        for i in 0..self.r {
            for k in 0..self.c {
                let x = self.a[i * 6 + k];
                if x == 0.0 {
                    continue;
                }
                for j in 0..b.c {
                    o.a[i * 6 + j] += x * b.a[k * 6 + j];
                }
            }
        }
        o
    }
    /// `selfᵀ · b`.
    pub fn tmul(&self, b: &Blk) -> Blk {
        debug_assert_eq!(self.r, b.r);
        let mut o = Blk::zeros(self.c, b.c);
        for k in 0..self.r {
            for i in 0..self.c {
                let x = self.a[k * 6 + i];
                if x == 0.0 {
                    continue;
                }
                for j in 0..b.c {
                    o.a[i * 6 + j] += x * b.a[k * 6 + j];
                }
            }
        }
        o
    }
    /// `self · bᵀ`.
    pub fn mul_t(&self, b: &Blk) -> Blk {
        debug_assert_eq!(self.c, b.c);
        let mut o = Blk::zeros(self.r, b.r);
        for i in 0..self.r {
            for j in 0..b.r {
                let mut s = 0.0;
                for k in 0..self.c {
                    s += self.a[i * 6 + k] * b.a[j * 6 + k];
                }
                o.a[i * 6 + j] = s;
            }
        }
        o
    }
    /// `self · x`.
    pub fn mv(&self, x: &[f64; 6]) -> [f64; 6] {
        let mut o = [0.0; 6];
        for (i, oi) in o.iter_mut().enumerate().take(self.r) {
            let mut s = 0.0;
            for (k, xk) in x.iter().enumerate().take(self.c) {
                s += self.a[i * 6 + k] * xk;
            }
            *oi = s;
        }
        o
    }
    /// `selfᵀ · x`.
    pub fn tmv(&self, x: &[f64; 6]) -> [f64; 6] {
        let mut o = [0.0; 6];
        for (k, xk) in x.iter().enumerate().take(self.r) {
            for (i, oi) in o.iter_mut().enumerate().take(self.c) {
                *oi += self.a[k * 6 + i] * xk;
            }
        }
        o
    }
    pub fn sub_assign(&mut self, b: &Blk) {
        for (x, y) in self.a.iter_mut().zip(b.a.iter()) {
            *x -= y;
        }
    }
    pub fn neg(&self) -> Blk {
        let mut o = *self;
        o.a.iter_mut().for_each(|x| *x = -*x);
        o
    }
    /// The inverse of a square block by Gauss–Jordan elimination with partial pivoting.
    pub fn inverse(&self) -> Result<Blk, String> {
        let n = self.r;
        debug_assert_eq!(n, self.c);
        let mut m = *self;
        let mut inv = Blk::zeros(n, n);
        for i in 0..n {
            inv.a[i * 6 + i] = 1.0;
        }
        for col in 0..n {
            let mut piv = col;
            for r in col + 1..n {
                if m.a[r * 6 + col].abs() > m.a[piv * 6 + col].abs() {
                    piv = r;
                }
            }
            let p = m.a[piv * 6 + col];
            if p.abs() < 1e-300 || !p.is_finite() {
                return Err("singular block (dependent constraints or a massless body)".into());
            }
            if piv != col {
                for j in 0..6 {
                    m.a.swap(piv * 6 + j, col * 6 + j);
                    inv.a.swap(piv * 6 + j, col * 6 + j);
                }
            }
            let k = 1.0 / p;
            for j in 0..n {
                m.a[col * 6 + j] *= k;
                inv.a[col * 6 + j] *= k;
            }
            for r in 0..n {
                if r == col {
                    continue;
                }
                let f = m.a[r * 6 + col];
                if f == 0.0 {
                    continue;
                }
                for j in 0..n {
                    m.a[r * 6 + j] -= f * m.a[col * 6 + j];
                    inv.a[r * 6 + j] -= f * inv.a[col * 6 + j];
                }
            }
        }
        Ok(inv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_of_a_symmetric_block() {
        let mut a = Blk::zeros(5, 5);
        for i in 0..5 {
            for j in 0..5 {
                a.set(
                    i,
                    j,
                    1.0 / (1.0 + i as f64 + j as f64) + if i == j { 2.0 } else { 0.0 },
                );
            }
        }
        let p = a.mul(&a.inverse().unwrap());
        for i in 0..5 {
            for j in 0..5 {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((p.get(i, j) - e).abs() < 1e-13);
            }
        }
    }
}
