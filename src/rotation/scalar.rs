//! The number type the rotation kernels are written over, so that the same code runs on `f64`
//! (what every other function uses) and on [`Counted`], which counts every arithmetic operation
//! it takes part in (report §1.6: operation counts measured, not estimated).

use std::cell::Cell;
use std::ops::{Add, Div, Mul, Neg, Sub};

use serde::Serialize;

/// What the kernels need of a number. Constants made with [`Real::constant`] cost nothing.
pub trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// A constant (free: not counted as an operation).
    fn constant(v: f64) -> Self;
    /// √self.
    fn sqrt(self) -> Self;
    /// The value as an `f64`.
    fn value(self) -> f64;
}

impl Real for f64 {
    fn constant(v: f64) -> Self {
        v
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn value(self) -> f64 {
        self
    }
}

/// How many operations of each kind ran. A subtraction counts as an addition, as in the report.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct OpCount {
    /// Multiplications.
    pub multiplications: u64,
    /// Additions and subtractions.
    pub additions: u64,
    /// Negations (sign changes).
    pub negations: u64,
    /// Divisions.
    pub divisions: u64,
    /// Square roots.
    pub square_roots: u64,
}

thread_local! {
    static COUNT: Cell<OpCount> = Cell::new(OpCount::default());
}

fn bump(f: impl FnOnce(&mut OpCount)) {
    COUNT.with(|c| {
        let mut n = c.get();
        f(&mut n);
        c.set(n);
    });
}

/// An `f64` that counts, per thread, every multiplication, addition (or subtraction), negation,
/// division and square root it takes part in.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub struct Counted(pub f64);

/// Runs `f` on counting numbers and returns its result with the operations it took.
pub fn count_ops<R>(f: impl FnOnce() -> R) -> (R, OpCount) {
    COUNT.with(|c| c.set(OpCount::default()));
    let r = f();
    (r, COUNT.with(|c| c.get()))
}

impl Add for Counted {
    type Output = Counted;
    fn add(self, o: Counted) -> Counted {
        bump(|n| n.additions += 1);
        Counted(self.0 + o.0)
    }
}
#[allow(clippy::suspicious_arithmetic_impl)] // the counter, not the arithmetic
impl Sub for Counted {
    type Output = Counted;
    fn sub(self, o: Counted) -> Counted {
        bump(|n| n.additions += 1);
        Counted(self.0 - o.0)
    }
}
#[allow(clippy::suspicious_arithmetic_impl)] // the counter, not the arithmetic
impl Mul for Counted {
    type Output = Counted;
    fn mul(self, o: Counted) -> Counted {
        bump(|n| n.multiplications += 1);
        Counted(self.0 * o.0)
    }
}
#[allow(clippy::suspicious_arithmetic_impl)] // the counter, not the arithmetic
impl Div for Counted {
    type Output = Counted;
    fn div(self, o: Counted) -> Counted {
        bump(|n| n.divisions += 1);
        Counted(self.0 / o.0)
    }
}
impl Neg for Counted {
    type Output = Counted;
    fn neg(self) -> Counted {
        bump(|n| n.negations += 1);
        Counted(-self.0)
    }
}
impl Real for Counted {
    fn constant(v: f64) -> Self {
        Counted(v)
    }
    fn sqrt(self) -> Self {
        bump(|n| n.square_roots += 1);
        Counted(self.0.sqrt())
    }
    fn value(self) -> f64 {
        self.0
    }
}
