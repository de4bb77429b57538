//! The roll-control actuator between controller and plant (docs/model.md §9): a first-order lag
//! from the command, clipped to the position limit, with the lag's rate limited:
//!
//! u̇ = clamp((sat(u_cmd) − u)/τ, −rate_max, rate_max),  sat(v) = clamp(v, −u_max, u_max).
//!
//! The right-hand side is continuous (Lipschitz) in u and u_cmd, and its partial derivatives jump
//! at the two kinks (§9.3). With u_cmd held over a step the solution is known in closed form
//! (§9.4), so [`Actuator::step`] is exact: no integrator, no tolerance, any τ > 0.

mod params;

pub use params::ActuatorParams;

use serde::{Deserialize, Serialize};

use crate::params::ParamError;

/// The actuator: its tunable parameters and its state, the applied roll acceleration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Actuator {
    /// τ (s).
    pub tau: f64,
    /// rate_max (rad/s³).
    pub rate_max: f64,
    /// u_max (rad/s²).
    pub u_max: f64,
    /// The applied roll acceleration u (rad/s²), the plant's input.
    pub u: f64,
}

/// ∂u̇/∂(u, u_cmd) (§9.3).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ActuatorJacobian {
    /// ∂u̇/∂u: −1/τ on the lag, 0 where the rate limit holds.
    pub d_u: f64,
    /// ∂u̇/∂u_cmd: 1/τ on the lag with the command inside the position limit, 0 otherwise.
    pub d_u_cmd: f64,
}

/// ∂u̇/∂(τ, rate_max, u_max) (§9.3): the parameters as knowns of the right-hand side.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ActuatorParameterJacobian {
    /// ∂u̇/∂τ: −(sat(u_cmd) − u)/τ² on the lag, 0 where the rate limit holds.
    pub d_tau: f64,
    /// ∂u̇/∂rate_max: the sign of the lag's rate where the rate limit holds, 0 on the lag.
    pub d_rate_max: f64,
    /// ∂u̇/∂u_max: sign(u_cmd)/τ on the lag with the command clipped, 0 otherwise.
    pub d_u_max: f64,
}

/// Which limits act at a point (u, u_cmd): each strictly beyond its kink (§9.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ActiveLimits {
    /// |u_cmd| > u_max: the command is clipped.
    pub position: bool,
    /// |sat(u_cmd) − u|/τ > rate_max: u moves at the rate limit.
    pub rate: bool,
}

impl Actuator {
    pub fn new(params: &ActuatorParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { tau: params.tau, rate_max: params.rate_max, u_max: params.u_max, u: params.u0 })
    }

    /// Takes over the tunable parameters of `next` (τ, rate_max, u_max; all three are tunable)
    /// after validating it; the state carries over, and a u beyond a lowered u_max returns inside
    /// by the dynamics (§9.1). `Err` changes nothing.
    pub fn retune(&mut self, next: &ActuatorParams) -> Result<(), ParamError> {
        next.validate()?;
        (self.tau, self.rate_max, self.u_max) = (next.tau, next.rate_max, next.u_max);
        Ok(())
    }

    /// Checks an actuator restored from a saved state against its parameters: the same tunables
    /// and a finite state (any finite u: a Model Exchange integrator may set one beyond u_max).
    pub fn check_restored(&self, params: &ActuatorParams) -> Result<(), String> {
        let fresh = Actuator::new(params).map_err(|e| e.to_string())?;
        if (fresh.tau, fresh.rate_max, fresh.u_max) != (self.tau, self.rate_max, self.u_max) {
            return Err("the actuator's tau, rate_max or u_max differ from its parameters".into());
        }
        if !self.u.is_finite() {
            return Err(format!("u = {} is not finite", self.u));
        }
        Ok(())
    }

    /// sat(u_cmd): the command clipped to [−u_max, u_max].
    #[inline]
    pub fn target(&self, u_cmd: f64) -> f64 {
        u_cmd.clamp(-self.u_max, self.u_max)
    }

    /// The lag's rate (sat(u_cmd) − u)/τ before the rate limit.
    #[inline]
    fn lag_rate(&self, u: f64, u_cmd: f64) -> f64 {
        (self.target(u_cmd) - u) / self.tau
    }

    /// u̇ at the state `u` under the command `u_cmd` (docs/model.md §9.1).
    #[inline]
    pub fn derivative(&self, u: f64, u_cmd: f64) -> f64 {
        self.lag_rate(u, u_cmd).clamp(-self.rate_max, self.rate_max)
    }

    /// The limits that act at (u, u_cmd), each strictly beyond its kink: at a kink the linear side
    /// counts (§9.3).
    pub fn active_limits(&self, u: f64, u_cmd: f64) -> ActiveLimits {
        ActiveLimits { position: u_cmd.abs() > self.u_max, rate: self.lag_rate(u, u_cmd).abs() > self.rate_max }
    }

    /// The exact ∂u̇/∂(u, u_cmd) where u̇ is differentiable; at a kink the one-sided derivative
    /// of the linear (unlimited) side (docs/model.md §9.3).
    pub fn jacobian(&self, u: f64, u_cmd: f64) -> ActuatorJacobian {
        let limits = self.active_limits(u, u_cmd);
        if limits.rate {
            return ActuatorJacobian { d_u: 0.0, d_u_cmd: 0.0 };
        }
        let slope = 1.0 / self.tau;
        ActuatorJacobian { d_u: -slope, d_u_cmd: if limits.position { 0.0 } else { slope } }
    }

    /// The exact ∂u̇/∂(τ, rate_max, u_max) where u̇ is differentiable in them; at a kink the
    /// linear side's, as [`Actuator::jacobian`] (docs/model.md §9.3).
    pub fn parameter_jacobian(&self, u: f64, u_cmd: f64) -> ActuatorParameterJacobian {
        let limits = self.active_limits(u, u_cmd);
        let lag = self.lag_rate(u, u_cmd);
        if limits.rate {
            return ActuatorParameterJacobian { d_rate_max: lag.signum(), ..Default::default() };
        }
        ActuatorParameterJacobian {
            d_tau: -lag / self.tau,
            d_rate_max: 0.0,
            d_u_max: if limits.position { u_cmd.signum() / self.tau } else { 0.0 },
        }
    }

    /// Advances u over a step of length `h` ≥ 0 with `u_cmd` held, exactly (docs/model.md §9.4):
    /// at the rate limit, u moves linearly until it is within rate_max·τ of sat(u_cmd), then
    /// decays exponentially with time constant τ towards it. Finite inputs keep u finite.
    pub fn step(&mut self, h: f64, u_cmd: f64) {
        let (c, tau, r) = (self.target(u_cmd), self.tau, self.rate_max);
        let e = c - self.u;
        if self.active_limits(self.u, u_cmd).rate {
            // |e|/τ > r: the rate limit holds until |c − u| = r·τ, a time t1 = |e|/r − τ later
            // (> 0 but for rounding); u never passes c on the way.
            let t1 = e.abs() / r - tau;
            if h <= t1 {
                self.u += (r * h).copysign(e);
                return;
            }
            self.u = c - (r * tau).copysign(e) * (-(h - t1) / tau).exp();
        } else {
            self.u = c - e * (-h / tau).exp();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn actuator() -> Actuator {
        Actuator::new(&ActuatorParams::default()).unwrap()
    }

    /// Classical RK4 of [`Actuator::derivative`] with fine steps, for the exact step.
    fn rk4(a: &Actuator, mut u: f64, u_cmd: f64, h: f64, n: usize) -> f64 {
        let dt = h / n as f64;
        for _ in 0..n {
            let k1 = a.derivative(u, u_cmd);
            let k2 = a.derivative(u + dt / 2.0 * k1, u_cmd);
            let k3 = a.derivative(u + dt / 2.0 * k2, u_cmd);
            let k4 = a.derivative(u + dt * k3, u_cmd);
            u += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        u
    }

    #[test]
    fn the_right_hand_side_is_the_documented_one() {
        let a = actuator(); // tau 0.02, rate_max 80, u_max 20: the band rate_max·tau = 1.6
        assert_eq!(a.derivative(0.0, 1.0), 1.0 / 0.02); // the lag
        assert_eq!(a.derivative(0.0, 5.0), 80.0); // the rate limit
        assert_eq!(a.derivative(0.0, -5.0), -80.0);
        assert_eq!(a.derivative(19.5, 100.0), 0.5 / 0.02); // clipped command, then the lag
        assert_eq!(a.derivative(25.0, 100.0), -80.0); // beyond u_max (a lowered limit): back inside
        assert_eq!(a.derivative(20.0, 30.0), 0.0); // at the limit under a larger command: held
        assert_eq!(a.target(-1e300), -20.0);
    }

    #[test]
    fn the_jacobian_is_exact_off_the_kinks() {
        let a = actuator();
        let points = [(0.0, 1.0), (3.0, 2.5), (19.5, 100.0), (-19.0, -20.5), (0.0, 5.0), (10.0, -30.0), (25.0, 0.0)];
        for (u, u_cmd) in points {
            let j = a.jacobian(u, u_cmd);
            let d = 1e-7;
            let fd_u = (a.derivative(u + d, u_cmd) - a.derivative(u - d, u_cmd)) / (2.0 * d);
            let fd_c = (a.derivative(u, u_cmd + d) - a.derivative(u, u_cmd - d)) / (2.0 * d);
            assert!((j.d_u - fd_u).abs() <= 1e-6 * (1.0 + fd_u.abs()), "({u}, {u_cmd}): {j:?} vs {fd_u}");
            assert!((j.d_u_cmd - fd_c).abs() <= 1e-6 * (1.0 + fd_c.abs()), "({u}, {u_cmd}): {j:?} vs {fd_c}");
        }
        assert_eq!(a.jacobian(0.0, 1.0), ActuatorJacobian { d_u: -50.0, d_u_cmd: 50.0 });
        assert_eq!(a.jacobian(0.0, 5.0), ActuatorJacobian::default(), "rate limited");
        assert_eq!(a.jacobian(19.5, 100.0), ActuatorJacobian { d_u: -50.0, d_u_cmd: 0.0 }, "clipped");
    }

    #[test]
    fn the_parameter_jacobian_is_exact_off_the_kinks() {
        let a = actuator();
        let points = [(0.0, 1.0), (3.0, 2.5), (19.5, 100.0), (-19.0, -20.5), (0.0, 5.0), (10.0, -30.0), (25.0, 0.0)];
        for (u, u_cmd) in points {
            let j = a.parameter_jacobian(u, u_cmd);
            // Steps relative to each parameter: rate_max and u_max are 80 and 20.
            let fd = |d: f64, change: fn(&mut Actuator, f64)| {
                let (mut hi, mut lo) = (a.clone(), a.clone());
                change(&mut hi, d);
                change(&mut lo, -d);
                (hi.derivative(u, u_cmd) - lo.derivative(u, u_cmd)) / (2.0 * d)
            };
            let fds = [fd(1e-9, |a, d| a.tau += d), fd(1e-6, |a, d| a.rate_max += d), fd(1e-6, |a, d| a.u_max += d)];
            for (exact, fd) in [j.d_tau, j.d_rate_max, j.d_u_max].into_iter().zip(fds) {
                assert!((exact - fd).abs() <= 1e-6 * (1.0 + fd.abs()), "({u}, {u_cmd}): {j:?} vs {fds:?}");
            }
        }
        assert_eq!(a.parameter_jacobian(0.0, 1.0), ActuatorParameterJacobian { d_tau: -2500.0, ..Default::default() });
        assert_eq!(a.parameter_jacobian(0.0, -5.0).d_rate_max, -1.0, "rate limited downwards");
        assert_eq!(a.parameter_jacobian(19.5, 100.0).d_u_max, 50.0, "clipped on the lag");
    }

    #[test]
    fn at_a_kink_the_linear_side_counts() {
        let a = Actuator { tau: 0.5, rate_max: 4.0, u_max: 20.0, u: 0.0 }; // band 2, exact in binary
                                                                           // The rate kink |sat(u_cmd) − u| = rate_max·τ, and the position kink |u_cmd| = u_max.
        assert_eq!(a.active_limits(0.0, 2.0), ActiveLimits::default());
        assert_eq!(a.jacobian(0.0, 2.0), ActuatorJacobian { d_u: -2.0, d_u_cmd: 2.0 });
        assert_eq!(a.jacobian(19.0, 20.0), ActuatorJacobian { d_u: -2.0, d_u_cmd: 2.0 });
        assert_eq!(a.active_limits(19.0, 20.0 + 1e-12), ActiveLimits { position: true, rate: false });
        assert_eq!(a.active_limits(0.0, 2.0 + 1e-12), ActiveLimits { position: false, rate: true });
        assert_eq!(a.parameter_jacobian(0.0, 2.0), ActuatorParameterJacobian { d_tau: -8.0, ..Default::default() });
        assert_eq!(a.parameter_jacobian(19.0, 20.0).d_u_max, 0.0, "at the position kink: not clipped");
    }

    #[test]
    fn the_step_is_the_exact_solution() {
        let a = actuator();
        // On the lag, at the rate limit the whole step, and from the rate limit into the lag.
        for (u, u_cmd, h) in
            [(0.0, 1.0, 0.05), (0.0, 100.0, 0.1), (0.0, 100.0, 0.4), (15.0, -3.0, 0.3), (25.0, 0.0, 1.0)]
        {
            let mut b = Actuator { u, ..a.clone() };
            b.step(h, u_cmd);
            let reference = rk4(&a, u, u_cmd, h, 200_000);
            assert!(
                (b.u - reference).abs() <= 1e-9 * (1.0 + reference.abs()),
                "({u}, {u_cmd}, {h}): {} vs {reference}",
                b.u
            );
        }
        // The closed forms: 20 rad/s² from rest reaches the band 1.6 below it after 18.4/80 s.
        let mut b = a.clone();
        b.step(0.1, 100.0);
        assert_eq!(b.u, 8.0);
        let mut b = a.clone();
        b.step(0.23 + 0.02, 100.0);
        assert!((b.u - (20.0 - 1.6 * (-1.0f64).exp())).abs() < 1e-12, "{}", b.u);
        // Steps compose: two halves are one whole (to rounding).
        let (mut one, mut two) = (a.clone(), a.clone());
        one.step(0.3, 50.0);
        two.step(0.15, 50.0);
        two.step(0.15, 50.0);
        assert!((one.u - two.u).abs() < 1e-12, "{} vs {}", one.u, two.u);
    }

    #[test]
    fn the_state_stays_within_the_position_limit_and_never_overshoots() {
        let mut a = actuator();
        for k in 0..2000 {
            let u_cmd = 300.0 * (k as f64 * 0.37).sin();
            let (before, c) = (a.u, a.target(u_cmd));
            a.step(1e-3 * (1 + k % 7) as f64, u_cmd);
            assert!(a.u.abs() <= a.u_max, "{}", a.u);
            assert!((a.u - before) * (c - before) >= 0.0 && (a.u - c) * (before - c) >= 0.0, "passed the target");
        }
    }

    #[test]
    fn extreme_parameters_keep_the_state_finite() {
        for (tau, rate_max, u_max) in [(5e-324, 1e300, 1e300), (1e300, 5e-324, 1.0), (1e-300, 5e-324, 1e308)] {
            let mut a = Actuator { tau, rate_max, u_max, u: 0.0 };
            for u_cmd in [1e308, -1e308, 0.0, 3.0] {
                a.step(0.5, u_cmd);
                assert!(a.u.is_finite() && a.derivative(a.u, u_cmd).is_finite(), "{a:?}");
            }
        }
    }

    #[test]
    fn retune_validates_and_keeps_the_state() {
        let mut a = actuator();
        a.step(0.1, 100.0);
        let next = ActuatorParams { u_max: 5.0, rate_max: 40.0, ..ActuatorParams::default() };
        a.retune(&next).unwrap();
        assert_eq!((a.u, a.u_max, a.rate_max), (8.0, 5.0, 40.0));
        assert_eq!(a.derivative(8.0, 100.0), -40.0, "beyond the lowered limit: back inside at the rate limit");
        assert!(a.retune(&ActuatorParams { tau: 0.0, ..next.clone() }).is_err());
        assert_eq!(a.tau, 0.02, "a refused retune changes nothing");
        a.check_restored(&next).unwrap();
        assert!(a.check_restored(&ActuatorParams::default()).is_err());
    }
}
