//! Available control authority index (ACAI) of a possibly damaged rotor set.
//!
//! The attainable wrenches `{B_Ω diag(1 − λ) Ω² : 0 ≤ Ω² ≤ Ω_max²}` form a zonotope. The index is the
//! signed distance from the hover wrench `[m g, 0, 0, 0]` to the zonotope's boundary (Du, Quan & Cai,
//! "Controllability analysis for multirotor helicopter rotor degradation and failure", JGCD 2015):
//! positive when hover can be held with authority to spare in every direction, zero or negative
//! when some direction of the wrench space is lost (the vehicle is not controllable at hover).
//!
//! The axes have different units (N, N m), so each is divided by half the healthy zonotope's extent
//! on that axis; the index is dimensionless, and 1 would mean hover sits at the centre of a healthy
//! zonotope that is a cube. This scaling is our choice (docs/deviations.md).

use nalgebra::{Matrix3, SVector, Vector4};

use crate::ROTORS;
use crate::geometry::{PerRotor, RotorMap};
use crate::params::PlantParams;

/// The index for rotor losses `lambda` (λ_i = 1: dead rotor).
pub fn available_control_authority(params: &PlantParams, lambda: &PerRotor) -> f64 {
    let map = RotorMap::new(params);
    let full_speed = params.omega_max * params.omega_max;
    let scale: SVector<f64, 4> =
        SVector::from_fn(|j, _| 0.5 * full_speed * map.b_omega.row(j).abs().sum());
    let generators: [Vector4<f64>; ROTORS] = std::array::from_fn(|i| {
        let column = map.b_omega.column(i) * ((1.0 - lambda[i]) * full_speed);
        column.component_div(&scale)
    });
    let hover = Vector4::new(params.m * params.g, 0.0, 0.0, 0.0).component_div(&scale);

    let rank = nalgebra::SMatrix::<f64, 4, ROTORS>::from_columns(&generators).rank(1e-9);
    if rank < 4 {
        return 0.0; // a flat zonotope has no interior: hover is on its boundary at best
    }
    let mut authority = f64::INFINITY;
    for i in 0..ROTORS {
        for j in i + 1..ROTORS {
            for k in j + 1..ROTORS {
                let normal = orthogonal_complement(&generators[i], &generators[j], &generators[k]);
                let norm = normal.norm();
                if norm < 1e-9 {
                    continue; // the three generators span no facet
                }
                let n = normal / norm;
                let (mut high, mut low) = (0.0, 0.0);
                for g in &generators {
                    let along = n.dot(g);
                    if along > 0.0 {
                        high += along;
                    } else {
                        low += along;
                    }
                }
                let at = n.dot(&hover);
                authority = authority.min((high - at).min(at - low));
            }
        }
    }
    authority
}

/// The vector orthogonal to three vectors of ℝ⁴ (the 4-D cross product, by cofactors).
fn orthogonal_complement(a: &Vector4<f64>, b: &Vector4<f64>, c: &Vector4<f64>) -> Vector4<f64> {
    Vector4::from_fn(|row, _| {
        let keep: Vec<usize> = (0..4).filter(|&r| r != row).collect();
        let minor = Matrix3::from_fn(|r, col| [a, b, c][col][keep[r]]);
        let sign = if row % 2 == 0 { 1.0 } else { -1.0 };
        sign * minor.determinant()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Geometry;

    fn dead(rotors: &[usize]) -> PerRotor {
        PerRotor::from_fn(|i, _| if rotors.contains(&i) { 1.0 } else { 0.0 })
    }

    #[test]
    fn healthy_vehicle_has_positive_authority() {
        let p = PlantParams::default();
        assert!(available_control_authority(&p, &dead(&[])) > 0.2);
    }

    #[test]
    fn printed_map_loses_pitch_up_when_rotors_1_and_2_die() {
        // Only rotors 1 and 2 make positive pitch torque in the printed B_Ω.
        let p = PlantParams::default();
        let adjacent = available_control_authority(&p, &dead(&[0, 1]));
        assert!(adjacent <= 1e-12, "{adjacent}");
        let opposite = available_control_authority(&p, &dead(&[0, 4]));
        assert!(opposite > 0.0, "{opposite}");
        let single = available_control_authority(&p, &dead(&[0]));
        assert!(single > 0.0 && single < available_control_authority(&p, &dead(&[])));
    }

    #[test]
    fn star_survives_opposite_but_not_adjacent_same_spin_pair() {
        // With the printed spin pattern, rotors 1 and 2 turn the same way: losing both leaves too
        // little yaw torque of that sign once roll and pitch are balanced (index ≈ −0.18), while an
        // opposite pair keeps hover controllable (≈ +0.26).
        let p = PlantParams {
            geometry: Geometry::Star45,
            ..Default::default()
        };
        assert!(available_control_authority(&p, &dead(&[0, 1])) < 0.0);
        assert!(available_control_authority(&p, &dead(&[0, 4])) > 0.2);
    }

    #[test]
    fn coaxial_keeps_hover_with_one_dead_rotor_but_not_with_a_dead_arm() {
        // A dead rotor leaves its arm's other rotor, of the opposite spin: roll and pitch
        // authority remain on every arm, and yaw is balanced by the other arms (index > 0).
        // Both rotors of one arm dead: no rotor left to make that arm's roll/pitch moment, and
        // hover needs the diagonally opposite arm to idle: the index falls to ≤ 0.
        let p = PlantParams {
            geometry: Geometry::Coaxial,
            ..Default::default()
        };
        let healthy = available_control_authority(&p, &dead(&[]));
        for rotor in 0..8 {
            let one = available_control_authority(&p, &dead(&[rotor]));
            assert!(
                one > 0.0 && one < healthy,
                "rotor {}: {one} (healthy {healthy})",
                rotor + 1
            );
        }
        for arm in 0..4 {
            let both = available_control_authority(&p, &dead(&[2 * arm, 2 * arm + 1]));
            assert!(both <= 1e-12, "arm {}: {both}", arm + 1);
        }
    }

    #[test]
    fn complement_is_orthogonal() {
        let a = Vector4::new(1.0, 2.0, 0.5, -1.0);
        let b = Vector4::new(0.0, 1.0, 3.0, 2.0);
        let c = Vector4::new(2.0, -1.0, 1.0, 0.0);
        let n = orthogonal_complement(&a, &b, &c);
        assert!(n.dot(&a).abs() < 1e-12 && n.dot(&b).abs() < 1e-12 && n.dot(&c).abs() < 1e-12);
        assert!(n.norm() > 1.0);
    }
}
