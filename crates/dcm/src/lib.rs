//! Closed-form Divergent Component of Motion (DCM) reference trajectories and the DCM tracking
//! controller of Mesesan et al., "Dynamic Multi-contact Transitions for Humanoid Robots using
//! Divergent Component of Motion" (Sections III and IV).
//!
//! # Notation and units
//!
//! All quantities are expressed in the world frame, in SI units (m, s, kg, N).
//!
//! | symbol | code | meaning | unit |
//! | --- | --- | --- | --- |
//! | x | `com` | centre of mass (CoM) position | m |
//! | ξ | `xi`, `dcm` | Divergent Component of Motion | m |
//! | ν | `nu`, `vrp` | Virtual Repellent Point (VRP) | m |
//! | b | `b` | DCM time constant, b = √(Δz_vrp / g) | s |
//! | T | `duration` | duration of one trajectory segment | s |
//! | t_T = t / T | `t_t` | normalised segment time | 1 |
//! | b_T = b / T | `b_t` | normalised time constant | 1 |
//! | γ1 … γ4 | `gamma1` … `gamma4` | time-independent segment coefficients | m |
//! | K_ξ | `k_xi` | diagonal DCM feedback gain | 1/s |
//! | m | `mass` | total robot mass | kg |
//!
//! # Dynamics (Sec. III)
//!
//! ```text
//! ξ = x + b ẋ                                             (1)
//! ẋ = −(x − ξ) / b                                        (3), reference form (9)
//! ξ̇ = (ξ − ν) / b                                         (4), reference form (10)
//! f = m (x − ν) / b²                                      (5)
//! ẍ = (x − ν) / b²                                        (12)
//! ν = ξ_d − b ξ̇_d + (I + b K_ξ)(ξ − ξ_d)                  (7)  ⇒  ė_ξ = −K_ξ e_ξ   (8)
//! f = K_c (x_d − x) + D_c (ẋ_d − ẋ) + m ẍ_d               (13)
//! K_c = (m / b) K_ξ,   D_c = (m / b)(I + b K_ξ)           (14)
//! ```
//!
//! # Reference trajectory segment (Sec. IV-A), t ∈ [0, T]
//!
//! ```text
//! ν_d(t) = ν_d,0 + (10 t_T³ − 15 t_T⁴ + 6 t_T⁵)(ν_d,T − ν_d,0)                         (15)
//! ξ_d(t) = ν_d + b ν̇_d + b² ν̈_d + γ1 (t/b)(t_T + 2 b_T − 1) + γ2 + 2 γ3 e^{t/b}       (16)
//! γ1 = 360 b_T⁴ (ν_d,T − ν_d,0)
//! γ2 = γ1 (2 b_T − 1) + 60 b_T³ (ν_d,T − ν_d,0)
//! γ3 = ½ (ξ_d,0 − ν_d,0 − γ2)                                                         (17)
//! ξ_d,T = ν_d,T + 2 γ1 + γ2 + 2 γ3 e^{T/b}                                             (18)
//! ξ_d,0 = ν_d,0 + γ2 + e^{−T/b} (ξ_d,T − ν_d,T − 2 γ1 − γ2)                            (19)
//! x_d(t) = ν_d + b² ν̈_d + γ1 (2 t_T − 1) + γ3 e^{t/b} + γ4 e^{−t/b}
//! γ4 = γ1 − γ3 + (x_d,0 − ν_d,0)                                                       (20)
//! x_d,T = ν_d,T + γ1 + γ3 e^{T/b} + γ4 e^{−T/b}                                        (21)
//! ```
//!
//! # Sequence of segments (Sec. IV-B)
//!
//! Segments are chained with ν_d,0,i = ν_d,T,i−1, ξ_d,0,i = ξ_d,T,i−1 and x_d,0,i = x_d,T,i−1.
//! The final DCM ξ_d,T,N is chosen (typically the last VRP, so the robot comes to rest) and (19)
//! is applied backwards from the last segment; the first CoM is the measured CoM x_0.
//!
//! # Starting from the measured state
//!
//! The recursion alone leaves ξ_d,0,1 where the stances' VRPs put it. [`start_vrp`] solves the
//! first segment's start VRP ν_d,0,1 (affine in it, one division per axis) so that the plan
//! starts with the robot's DCM: ξ_d(0) = x_0 and hence ẋ_d(0) = 0 for a robot at rest; the
//! first segment then moves its VRP from ν_d,0,1 to the first stance's VRP along (15).
//!
//! # Numerics
//!
//! The DCM diverges forward in time as e^{t/b} (b ≈ 0.3 s, segments of up to 10 s), so this
//! crate never multiplies a huge γ3 by a huge e^{t/b}. With the backward recursion (19) the DCM
//! at both ends of every segment is known, and (18) gives
//! c_T := 2 γ3 e^{T/b} = ξ_d,T − ν_d,T − 2 γ1 − γ2, so the homogeneous term is evaluated as the
//! decaying product 2 γ3 e^{t/b} = c_T e^{−(T−t)/b}. The CoM (20) uses γ3 e^{t/b} = ½ c_T e^{−(T−t)/b}
//! and γ4 e^{−t/b}, which is decaying forward. The DCM at the end of a plan therefore equals its
//! target to rounding, for plans of any length. Velocities and accelerations come from (9),
//! (10) and (12); the VRP rates from differentiating (15).
//!
//! The polynomial coefficients γ1, γ2 grow as b_T⁴ and b_T⁵ for segments shorter than b, and
//! the closed form then cancels terms of size ≈ 720 b_T⁵ |Δν|, so the absolute rounding error
//! grows like b_T⁵. Measured against a fine RK4 integration (b = 0.303 s, |Δν| = 0.6 m): ≈ 1e-12 m
//! at T = 0.2 s (b_T = 1.5, the planner's T_min), 2e-11 m at 0.1 s, 8e-10 m at 0.05 s, 8e-8 m at
//! 0.02 s. Segments much shorter than b are accurate only to that level.
//!
//! # Real time
//!
//! [`Trajectory::eval`] and [`Segment::eval`] allocate nothing; [`Trajectory::rebuild`] reuses
//! the storage of the previous plan.

mod controller;
mod error;
mod segment;
mod segment_spec;
mod start;
mod state;
mod trajectory;
mod vrp;

pub use controller::DcmController;
pub use error::DcmError;
pub use nalgebra::Vector3;
pub use segment::Segment;
pub use segment_spec::SegmentSpec;
pub use start::{solve_start_vrp, start_vrp};
pub use state::DcmState;
pub use trajectory::Trajectory;
pub use vrp::{QuinticBlend, quintic_blend, quintic_point};

/// Default gravitational acceleration g (m/s²).
pub const GRAVITY: f64 = 9.81;

/// DCM time constant b = √(Δz_vrp / g) (s), Sec. III below eq. (1).
///
/// `dz_vrp` is the VRP height above the CoM at rest, i.e. the average CoM height above the
/// ground (m); `g` is the gravitational acceleration (m/s², e.g. [`GRAVITY`]). Non-positive or
/// non-finite inputs give NaN, zero or infinity; [`Trajectory::new`] rejects such a `b`.
///
/// ```
/// let b = mcdcm_dcm::time_constant(0.9, mcdcm_dcm::GRAVITY);
/// assert!((b - 0.302_9).abs() < 1e-4);
/// ```
pub fn time_constant(dz_vrp: f64, g: f64) -> f64 {
    (dz_vrp / g).sqrt()
}
