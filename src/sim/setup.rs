//! Checks shared by the GPU solver and the CPU twin before they accept a state, container,
//! parameter set, obstacles, moving wall or emitters, so both refuse exactly the same inputs.

use super::constants::MAX_OBSTACLES;
use super::emitter::Emitter;
use super::error::SimError;
use super::params::Params;
use super::state::{Aabb, InitialState, MovingWall, Obstacle};

/// Largest coordinate magnitude a container may reach, m. Far enough for any scene, near
/// enough that f32 positions keep sub-millimetre precision and cell indices fit in i32.
pub const MAX_COORDINATE: f32 = 1e5;
/// Most particles one solver accepts, whatever the device.
pub const MAX_PARTICLES: usize = 1 << 23;
/// Allowed smoothing radius to particle spacing ratio: below it particles barely see
/// neighbours, above it each one has hundreds and the solver crawls.
pub const H_OVER_SPACING: (f32, f32) = (1.2, 4.0);

pub fn check_container(c: &Aabb) -> Result<(), SimError> {
    let finite = c.min.is_finite() && c.max.is_finite();
    if !finite
        || c.min.abs().max_element() > MAX_COORDINATE
        || c.max.abs().max_element() > MAX_COORDINATE
    {
        return Err(SimError::State(format!(
            "the container must lie within ±{MAX_COORDINATE} m on every axis"
        )));
    }
    if c.size().min_element() <= 0.0 {
        return Err(SimError::State(
            "the container's max corner must exceed its min corner on every axis".into(),
        ));
    }
    Ok(())
}

/// The smoothing radii the solver accepts at `spacing`: the ratio is checked in `f32`, so
/// the bounds are the `f32`s nearest the ends that pass.
pub fn smoothing_range(spacing: f32) -> (f32, f32) {
    let (lo, hi) = H_OVER_SPACING;
    let (mut min, mut max) = (lo * spacing, hi * spacing);
    while min / spacing < lo {
        min = min.next_up();
    }
    while max / spacing > hi {
        max = max.next_down();
    }
    (min, max)
}

pub fn check_params(params: &Params, spacing: f32) -> Result<(), SimError> {
    params.validate()?;
    let ratio = params.smoothing_radius / spacing;
    let (lo, hi) = H_OVER_SPACING;
    if !(lo..=hi).contains(&ratio) {
        return Err(SimError::State(format!(
            "smoothing radius {} m is {ratio:.2}× the particle spacing {spacing} m; it must be \
             between {lo}× and {hi}×",
            params.smoothing_radius
        )));
    }
    Ok(())
}

pub fn check_state(state: &InitialState, params: &Params) -> Result<(), SimError> {
    if state.is_empty() {
        return Err(SimError::State(
            "the scene contains no fluid particles".into(),
        ));
    }
    if state.len() > MAX_PARTICLES {
        return Err(SimError::TooManyParticles {
            requested: state.len(),
            max: MAX_PARTICLES,
        });
    }
    if state.velocities.len() != state.len() {
        return Err(SimError::State(
            "positions and velocities differ in length".into(),
        ));
    }
    if !(state.spacing.is_finite() && state.spacing > 0.0) {
        return Err(SimError::State(
            "particle spacing must be a positive number".into(),
        ));
    }
    check_container(&state.container)?;
    if state.positions.iter().any(|p| !p.is_finite())
        || state.velocities.iter().any(|v| !v.is_finite())
    {
        return Err(SimError::State(
            "a particle position or velocity is not finite".into(),
        ));
    }
    check_params(params, state.spacing)
}

pub fn check_obstacles(obstacles: &[Obstacle]) -> Result<(), SimError> {
    if obstacles.len() > MAX_OBSTACLES as usize {
        return Err(SimError::State(format!(
            "{} obstacles is more than the {MAX_OBSTACLES} a scene may hold",
            obstacles.len()
        )));
    }
    for (i, o) in obstacles.iter().enumerate() {
        let far = match *o {
            Obstacle::Box { min, max } => min.abs().max(max.abs()).max_element(),
            Obstacle::Sphere { centre, radius } => centre.abs().max_element() + radius.abs(),
        };
        let degenerate = match *o {
            Obstacle::Box { min, max } => (max - min).min_element() <= 0.0,
            Obstacle::Sphere { radius, .. } => radius <= 0.0,
        };
        if !o.is_finite() || far > MAX_COORDINATE || degenerate {
            return Err(SimError::State(format!(
                "obstacle {} must be a finite, non-empty shape within ±{MAX_COORDINATE} m",
                i + 1
            )));
        }
    }
    Ok(())
}

pub fn check_emitters(emitters: &[Emitter]) -> Result<(), SimError> {
    match emitters.iter().position(|e| !e.is_valid()) {
        Some(i) => Err(SimError::State(format!(
            "emitter {} needs a finite position and direction, a rate within {}..{} per \
             second, a speed within {}..{} m/s and a radius within {}..{} m",
            i + 1,
            Emitter::RATE.min,
            Emitter::RATE.max,
            Emitter::SPEED.min,
            Emitter::SPEED.max,
            Emitter::RADIUS.min,
            Emitter::RADIUS.max,
        ))),
        None => Ok(()),
    }
}

pub fn check_wall(wall: Option<MovingWall>) -> Result<(), SimError> {
    match wall {
        Some(w) if !w.is_valid() => Err(SimError::State(format!(
            "a moving wall needs axis 0, 1 or 2, an amplitude within {}..{} m and a period \
             within {}..{} s",
            MovingWall::AMPLITUDE.min,
            MovingWall::AMPLITUDE.max,
            MovingWall::PERIOD.min,
            MovingWall::PERIOD.max
        ))),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smoothing_range_ends_are_the_last_radii_the_check_accepts() {
        for spacing in [0.001f32, 0.0123, 0.015, 0.02, 0.0337, 0.5, 1.0] {
            let (min, max) = smoothing_range(spacing);
            let params = |h: f32| Params {
                smoothing_radius: h,
                ..Params::default()
            };
            assert!(
                check_params(&params(min), spacing).is_ok(),
                "{spacing}: {min}"
            );
            assert!(
                check_params(&params(max), spacing).is_ok(),
                "{spacing}: {max}"
            );
            assert!(check_params(&params(min.next_down()), spacing).is_err());
            assert!(check_params(&params(max.next_up()), spacing).is_err());
        }
    }
}
