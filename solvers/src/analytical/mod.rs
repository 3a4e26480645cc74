//! Exact (semi-analytical) solutions that the FE results are verified against.
//!
//! * [`double_beam`]: free vibration of two Euler–Bernoulli beams joined by a uniform
//!   elastic layer, with any end conditions (seed Ch. 2, Eqs. 2-6 to 2-17);
//! * [`damped`]: complex natural frequencies with a viscoelastic layer (seed Ch. 3).

pub mod damped;
pub mod double_beam;
