//! The coupled model: the wing's beam, its lattice and its ailerons, and the mapping of beam
//! states to lattice sections and of aerodynamic station loads to beam nodal loads.
//!
//! The lattice has one station per beam node (spanwise panel edges at the nodes), so the
//! transfer is exact both ways: a section is the rigid cross-section at a node (position
//! `R_i`, axes `C^{AB}(ψ_i)`), and the UVLM reduces its panel forces to a force and a moment
//! about each node (conservative: same resultant and moment about any point).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::AeroelasticError;
use crate::beam::{BeamModel, BeamState, LoadFrame, NodalLoad};
use crate::math::rotation::{crv_to_rotation, tangent};
use crate::uvlm::{AeroForces, ControlSurfaceSpec, Lattice, Section};
use crate::wing::{Support, WingDefinition};

/// Aileron geometry: trailing-edge panels over a spanwise range of each semi-span.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct AileronLayout {
    /// Inboard end, as a fraction of the semi-span from the root. Default 0.75.
    pub span_start: f64,
    /// Outboard end, as a fraction of the semi-span from the root. Default 1.0.
    pub span_end: f64,
    /// Aileron chord as a fraction of the wing chord (the hinge line is at 1 − this from
    /// the leading edge). Default 0.25.
    pub chord_fraction: f64,
}

impl Default for AileronLayout {
    fn default() -> Self {
        Self { span_start: 0.75, span_end: 1.0, chord_fraction: 0.25 }
    }
}

impl AileronLayout {
    /// Check the ranges.
    pub fn validate(&self) -> Result<(), String> {
        if !(0.0 <= self.span_start && self.span_start < self.span_end && self.span_end <= 1.0) {
            return Err("need 0 ≤ span_start < span_end ≤ 1".into());
        }
        if !(self.chord_fraction > 0.0 && self.chord_fraction < 1.0) {
            return Err("chord_fraction must be in (0, 1)".into());
        }
        Ok(())
    }
}

/// Which aileron.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Port (x < 0), deflection β_L.
    Left,
    /// Starboard (x > 0), deflection β_R.
    Right,
}

/// The coupled aeroelastic model of a wing.
#[derive(Debug, Clone)]
pub struct AeroelasticModel {
    /// The wing description.
    pub wing: WingDefinition,
    /// Its beam (nodes = lattice stations).
    pub beam: BeamModel,
    /// Its lattice.
    pub lattice: Lattice,
    /// The side of each control surface of the lattice, in lattice order.
    pub ailerons: Vec<Side>,
    /// Spanwise extent of the ailerons actually modelled, as fractions of the semi-span
    /// (the requested ends rounded to the nearest beam node).
    pub aileron_span: Option<(f64, f64)>,
}

impl AeroelasticModel {
    /// Build the model of `wing` with `chordwise_panels` panels and the given ailerons.
    pub fn new(
        wing: &WingDefinition,
        gravity: bool,
        sideslip: bool,
        chordwise_panels: usize,
        aileron: Option<&AileronLayout>,
    ) -> Result<Self, AeroelasticError> {
        let beam = wing.beam_model_with(gravity, sideslip)?;
        let reference = BeamState::reference(&beam);
        let sections = sections(wing, &beam, &reference);
        let n = wing.elements;
        let mut specs = Vec::new();
        let mut sides = Vec::new();
        let mut span = None;
        if let Some(a) = aileron {
            a.validate().map_err(AeroelasticError::InvalidSettings)?;
            // Node offsets from the root of the semi-span (n elements per semi-span for a
            // cantilever, n / 2 for a hinged full span), 2 nodes per element.
            let nodes_per_semi = match wing.support {
                Support::Hinge => n,
                Support::Cantilever => 2 * n,
            };
            let start = (a.span_start * nodes_per_semi as f64).round() as usize;
            let end = (a.span_end * nodes_per_semi as f64).round() as usize;
            if end <= start {
                return Err(AeroelasticError::InvalidSettings(
                    "the aileron is shorter than one beam node spacing".into(),
                ));
            }
            span = Some((start as f64 / nodes_per_semi as f64, end as f64 / nodes_per_semi as f64));
            let hinge_fraction = 1.0 - a.chord_fraction;
            let root = wing.root_node();
            if wing.support == Support::Hinge {
                specs.push(ControlSurfaceSpec {
                    station_start: root - end,
                    station_end: root - start,
                    hinge_fraction,
                });
                sides.push(Side::Left);
            }
            specs.push(ControlSurfaceSpec {
                station_start: root + start,
                station_end: root + end,
                hinge_fraction,
            });
            sides.push(Side::Right);
        }
        let lattice = Lattice::new(chordwise_panels, &sections, &specs)?;
        Ok(Self { wing: wing.clone(), beam, lattice, ailerons: sides, aileron_span: span })
    }

    /// The lattice sections of a beam state, in A.
    pub fn sections(&self, state: &BeamState) -> Vec<Section> {
        sections(&self.wing, &self.beam, state)
    }

    /// Control-surface deflections in lattice order for the antisymmetric pair
    /// (β_L, β_R) (rad, + = trailing edge down).
    pub fn deflections(&self, left: f64, right: f64) -> Vec<f64> {
        self.ailerons.iter().map(|s| if *s == Side::Left { left } else { right }).collect()
    }
}

fn sections(wing: &WingDefinition, beam: &BeamModel, state: &BeamState) -> Vec<Section> {
    (0..beam.node_count())
        .map(|i| Section {
            position: state.position(i),
            axes: crv_to_rotation(&state.crv(i)),
            chord: wing.chord_m,
            elastic_axis: wing.elastic_axis,
        })
        .collect()
}

/// Section velocities relative to A: reference-point velocity `Ṙ_i` (m/s) and angular
/// velocity `C T(ψ) ψ̇` (rad/s, A components).
pub fn section_velocities(beam: &BeamModel, state: &BeamState) -> (Vec<Vector3<f64>>, Vec<Vector3<f64>>) {
    (0..beam.node_count())
        .map(|i| {
            let psi = state.crv(i);
            (state.velocity(i), crv_to_rotation(&psi) * (tangent(&psi) * state.crv_rate(i)))
        })
        .unzip()
}

/// Beam nodal loads (dead, in A) from the UVLM station loads (in A).
pub fn nodal_loads(forces: &AeroForces) -> Vec<NodalLoad> {
    forces
        .station_force
        .iter()
        .zip(&forces.station_moment)
        .enumerate()
        .map(|(node, (f, m))| NodalLoad { node, force: *f, moment: *m, frame: LoadFrame::Body })
        .collect()
}
