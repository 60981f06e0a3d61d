//! [`WheelContact`]: one wheel against the terrain and any number of fixed obstacles, as a
//! component at the wheel body's 6-D port (seed Fig. 5, Fig. B.4 and §4: "the forces applied on
//! the wheel by the terrain and the obstacles are added via a 1-junction").
//!
//! Each evaluation, per environment surface E (pose `X_WE`):
//! 1. positions: the wheel's pose relative to E, `X_ES = X_WE⁻¹ X_WS` (seed B.18), and the
//!    closest pair, by one of the two tracking methods of issue 4 ([`TrackingMethod`]):
//!    - projection (method b, the default): Newton projection warm-started from the last
//!      accepted step (the warm start changes only in `after_step`, so an evaluation is a pure
//!      function of the state);
//!    - kinematics (method a): the contact coordinates (u₁, v₁, u₂, v₂, ψ, d) are component
//!      states ([`crate::tracked_coords`]), read from the state, and their rates come from the
//!      generalised contact equations driven by the relative twist `V_ES_E` (B.19);
//! 2. contacts: the contact frame, penetration and its rate, and the relative twist in C
//!    ([`crate::contact_frame`]);
//! 3. forces: the pair's [`InteractionModel`], switched in only under overlap;
//! 4. the wrench on the wheel, `F_W = Ad(X_WC)^{-T} F_C` (seed B.19's adjoint), summed over the
//!    pairs at the wheel's port; the environment receives `−F` at the same point.
//!
//! State: the component holds none. Its continuous states (spring extensions, tracked contact
//! coordinates) and its discrete states (each pair's warm start, [`COORD_STATES`] numbers in
//! the [`crate::tracked_coords`] layout) come from the simulation state, and so does the shared
//! rut map.
//!
//! Multi-pass: a wong-reece terrain pair may use the terrain state's rut map
//! ([`roverdyn_system::RutMap`]). Evaluations read the deepest rut over the patch ahead of the
//! contact point into the model's soil memory (reloading along seed C.4); `after_step` records
//! the accepted sinkage under the contact.
//!
//! Energy: with `H_c` the springs' energy, the dissipated power is `−P_port − dH_c/dt`, the
//! component's energy contract solved for the resistor, with `P_port = F_W · V_WB_W` paired
//! exactly (notation.md). `dH_c/dt` comes from the exact penetration rate and the extension
//! rates, so the assembly audit checks that the geometry, the kinematics and the integration
//! agree.

use crate::contact_damper;
use crate::contact_frame::{ContactKinematics, contact_kinematics};
use crate::error::ContactError;
use crate::interaction::{InteractionModel, InteractionOutput};
use crate::located_key::LocatedKey;
use crate::sampling::{Reading, push_signals_or_nan, sample_readings, stored_energy_or_nan};
use crate::tracked_coords::{self, COORD_STATES};
use nalgebra::{DVector, Vector3};
use roverdyn_geometry::contact::{
    ContactCoords, ContactSolution, FootJet, InitialContactOptions, ProjectionOptions,
    TrackingMethod, contact_rate, foot_in_closed_form, initial_contact, project_settled,
    sphere_contact_with,
};
use roverdyn_geometry::shapes::{EnvironmentSurface, WheelSurface};
use roverdyn_geometry::{GeometryError, Surface};
use roverdyn_multibody::{
    self as mb, BodyDamper, BodyId, Expressed, ExternalWrench, FramePort, Model, Workspace,
};
use roverdyn_spatial::{Pose, Twist, Wrench};
use roverdyn_system::{
    Component, ComponentPower, ComponentSample, ComponentStage, ComponentStates,
    ComponentStatesMut, Footprint, MechanismView, PortEfforts, PortUse, TerrainState,
};
use roverdyn_terramechanics::SoilMemory;
use roverdyn_terramechanics::models::{ContactInput, WheelState};
use roverdyn_terramechanics::slip::slip_ratio;
use std::sync::Arc;

/// One environment surface the wheel may touch.
#[derive(Debug, Clone)]
struct Pair {
    label: String,
    /// Shared with the section's other wheels (see [`crate::environment`]).
    surface: Arc<EnvironmentSurface>,
    x_we: Pose,
    /// `X_EW = X_WE⁻¹`, formed once: every located pair needs the wheel's pose in E (B.18).
    x_ew: Pose,
    interaction: InteractionModel,
    /// Offset of its two spring states in the component's state slice, if it has springs.
    state_offset: Option<usize>,
    /// Offset of its [`COORD_STATES`] contact-coordinate states, with kinematics tracking.
    coords_offset: Option<usize>,
    /// Offset of its warm start (the contact coordinates of the last accepted step, the
    /// Newton start) in the component's discrete states, [`COORD_STATES`] long.
    warm_offset: usize,
    /// Closest pair at the initial pose, if [`WheelContact::initialize`] was called: the
    /// initial warm start.
    initial: Option<ContactCoords>,
    /// This pair's use of the terrain state's rut map, if multi-pass is on.
    memory: Option<RutUse>,
    /// The radius of a sphere about E's origin that holds the surface \[m\] (obstacles), for
    /// the broadphase; `None` for terrains, which are always solved.
    bound_m: Option<f64>,
}

/// A pair's place in the terrain state's rut map.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RutUse {
    cell_m: f64,
    user: usize,
}

/// Everything one pair contributes at one instant.
#[derive(Debug, Clone, Copy)]
pub struct PairReading {
    /// The contact coordinates found.
    pub coords: ContactCoords,
    /// Contact frame, penetration, relative twist.
    pub kinematics: ContactKinematics,
    /// The model input built from them.
    pub input: ContactInput,
    /// The model's answer and the spring bookkeeping.
    pub interaction: InteractionOutput,
    /// Wrench of the environment on the wheel, spatial, world frame at the world origin.
    pub wrench_w: Wrench,
    /// Whether the pair overlaps (the model is switched in).
    pub in_contact: bool,
    /// The rut depth the model reloaded on: the terrain memory's deepest sinkage over the
    /// patch ahead of the contact point [m] (0 on virgin soil or without a memory).
    pub rut_depth_m: f64,
}

impl Reading for PairReading {
    fn interaction(&self) -> &InteractionOutput {
        &self.interaction
    }
}

/// Where a pair touches and how the wheel moves there (a [`PairReading`] without the forces).
#[derive(Clone, Copy, Debug, Default)]
struct Located {
    coords: ContactCoords,
    kinematics: ContactKinematics,
    input: ContactInput,
    /// How the closest pair depended on the warm start.
    warm: WarmUse,
    /// The terrain's height jet at the closest pair's environment parameters, which the
    /// after-step writes as the next warm start: the next solve from there reads it instead of
    /// evaluating it (`sphere_contact_with`; `None` where no foot was solved on a terrain).
    foot_jet: Option<FootJet>,
}

/// How a located pair depended on its warm start, and so which warm start may reuse it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum WarmUse {
    /// Not at all (a closed form, or tracked coordinates): any warm start.
    Unread,
    /// Read, but the answer is settled: from the warm start it writes (itself) the same
    /// answer comes back ([`sphere_contact`], [`project_settled`]).
    Settled,
    /// Read: only the same warm start.
    #[default]
    Read,
}

/// A pair as the after-step stage located it, with the bits it was located from; written in
/// place each step (a `Located` and its key are 600 bytes, and moving them through return
/// values cost as much as locating a pair on a plane).
#[derive(Clone, Copy, Debug, Default)]
struct AdoptedPair {
    key: LocatedKey,
    at: Located,
    /// Whether `key` and `at` hold a located pair.
    valid: bool,
}

/// A wheel's contacts with its environment, as a [`Component`] at the wheel body's port.
#[derive(Debug, Clone)]
pub struct WheelContact {
    name: String,
    body_name: String,
    port: FramePort,
    wheel: WheelSurface,
    radius_m: f64,
    width_m: f64,
    rest_speed_m_per_s: f64,
    pairs: Vec<Pair>,
    n_states: usize,
    tracking: TrackingMethod,
    /// The first evaluation failure since the last `take_error`.
    error: Option<String>,
    /// Scratch for the readings of one evaluation, so the rate evaluation does not allocate.
    readings: Vec<PairReading>,
    /// Scratch for the after-step's sinkages, so the step does not allocate.
    sinkages: Vec<Option<f64>>,
    /// Each pair as the after-step stage located it, with the bits it was located from: the
    /// next evaluation at that same state (the next step's first) adopts it.
    adopted: Vec<AdoptedPair>,
    /// How many times a pair's contact geometry was solved in evaluations and after-steps
    /// (adoptions and broadphase skips not counted).
    solves: u64,
    /// Whether an evaluation adopts what the after-step stage located (on by default; off
    /// solves every evaluation's geometry, for comparison).
    adoption: bool,
    projection: ProjectionOptions,
    search: InitialContactOptions,
    /// The radius of a sphere about the wheel centre that holds the wheel \[m\].
    wheel_bound_m: f64,
    /// Whether a rate evaluation skips the pairs the broadphase puts out of reach (on by
    /// default; off solves every pair's geometry, for comparison).
    broadphase: bool,
}

/// How much farther apart than their bounding spheres' radii a wheel and an obstacle must be
/// for the broadphase to skip the pair \[m\]: far above the bounds' rounding (1e-16 m) and
/// the projection's step tolerance (1e-12 m), so a skipped pair is surely separated.
pub const BROADPHASE_MARGIN_M: f64 = 1e-3;

/// Which pairs an evaluation solves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Reach {
    /// Every pair, for the recorder (its columns need every pair's geometry).
    All,
    /// The pairs within reach of the broadphase; the others are separated.
    Near,
}

/// Per-pair signal suffixes, in output order; columns are `<wheel>.<surface label>.<suffix>`.
/// Forces are the environment's on the wheel in the contact frame (x heading, y left, z
/// normal); `env_force_*` / `env_moment_*` are the opposite wrench the environment's port
/// receives, world axes, moment about the contact point; the contact point is in the world.
/// A pair with terrain memory appends `rut_depth_m` ([`PairReading::rut_depth_m`]).
const PAIR_SIGNALS: [&str; 19] = [
    "in_contact",
    "normal_force_n",
    "longitudinal_force_n",
    "lateral_force_n",
    "axle_moment_nm",
    "penetration_m",
    "sinkage_m",
    "slip",
    "slip_angle_rad",
    "contact_x_m",
    "contact_y_m",
    "contact_z_m",
    "env_force_x_n",
    "env_force_y_n",
    "env_force_z_n",
    "env_moment_x_nm",
    "env_moment_y_nm",
    "env_moment_z_nm",
    "stored_energy_j",
];

impl WheelContact {
    /// A wheel on body `body` whose surface frame S (origin at the wheel centre, z along the
    /// axle, the geometry crate's wheel convention) sits at `x_bs` in the body frame.
    /// `radius_m` and `width_m` are the rim's, used by the soil models.
    pub fn new(
        name: impl Into<String>,
        model: &Model,
        body: &str,
        x_bs: Pose,
        wheel: WheelSurface,
        radius_m: f64,
        width_m: f64,
    ) -> Result<Self, ContactError> {
        let name = name.into();
        let id = model.body_by_name(body).ok_or_else(|| {
            ContactError::invalid(format!("{name}.body"), format!("no body named `{body}`"))
        })?;
        for (field, v) in [("radius_m", radius_m), ("width_m", width_m)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ContactError::invalid(
                    format!("{name}.{field}"),
                    format!("must be > 0, got {v}"),
                ));
            }
        }
        Ok(Self {
            name,
            body_name: body.to_string(),
            port: FramePort {
                body: id,
                x_bf: x_bs,
            },
            wheel_bound_m: wheel.bounding_radius_m(),
            broadphase: true,
            wheel,
            radius_m,
            width_m,
            rest_speed_m_per_s: 1e-3,
            pairs: Vec::new(),
            n_states: 0,
            tracking: TrackingMethod::Projection,
            error: None,
            readings: Vec::new(),
            sinkages: Vec::new(),
            adopted: Vec::new(),
            solves: 0,
            adoption: true,
            projection: ProjectionOptions::default(),
            search: InitialContactOptions::default(),
        })
    }

    /// Below this speed of both the axle and the rim the slip ratio and slip angle signals are
    /// reported as 0 (the 0/0 of a wheel at rest).
    pub fn set_rest_speed(&mut self, rest_speed_m_per_s: f64) -> &mut Self {
        self.rest_speed_m_per_s = rest_speed_m_per_s;
        self
    }

    /// Adds an environment surface at world pose `x_we` with its interaction model; `label`
    /// prefixes its output signals (`terrain`, `obstacle0`, …).
    pub fn add_surface(
        &mut self,
        label: impl Into<String>,
        surface: impl Into<Arc<EnvironmentSurface>>,
        x_we: Pose,
        interaction: InteractionModel,
    ) -> &mut Self {
        let surface: Arc<EnvironmentSurface> = surface.into();
        self.pairs.push(Pair {
            label: label.into(),
            bound_m: surface.bounding_radius_m(),
            surface,
            x_we,
            x_ew: x_we.inverse(),
            interaction,
            state_offset: None,
            coords_offset: None,
            warm_offset: 0,
            initial: None,
            memory: None,
        });
        self.layout_states();
        self
    }

    /// The environment surface of the pair `label`, shared with the other wheels of a section.
    pub fn surface(&self, label: &str) -> Option<&Arc<EnvironmentSurface>> {
        self.pairs
            .iter()
            .find(|p| p.label == label)
            .map(|p| &p.surface)
    }

    /// Makes the pair `label` (a wong-reece terrain) read and write the terrain state's rut map
    /// (multi-pass, [`roverdyn_system::terrain_state`]) of cell side `cell_m`, as user `user`
    /// (each wheel sharing the map needs its own id). Only wong-reece pairs reload along C.4, so
    /// other models are rejected.
    pub fn set_terrain_memory(
        &mut self,
        label: &str,
        cell_m: f64,
        user: usize,
    ) -> Result<&mut Self, ContactError> {
        let name = &self.name;
        let p = self
            .pairs
            .iter_mut()
            .find(|p| p.label == label)
            .ok_or_else(|| {
                ContactError::invalid(format!("{name}.{label}"), "no such surface on the wheel")
            })?;
        if !p.interaction.reads_terrain_memory() {
            return Err(ContactError::invalid(
                format!("{name}.{label}.terrain_memory"),
                format!(
                    "multi-pass memory needs the wong-reece model, got {}",
                    p.interaction.law_name()
                ),
            ));
        }
        p.memory = Some(RutUse { cell_m, user });
        Ok(self)
    }

    /// Chooses how every pair's closest pair is tracked (default: projection). With
    /// [`TrackingMethod::Kinematics`] each pair adds [`COORD_STATES`] states.
    pub fn set_tracking(&mut self, tracking: TrackingMethod) -> &mut Self {
        self.tracking = tracking;
        self.layout_states();
        self
    }

    /// The tracking method in use.
    pub fn tracking(&self) -> TrackingMethod {
        self.tracking
    }

    /// Turns the broadphase of the rate evaluations on (the default) or off. Either way the
    /// numbers are the same bit for bit: a skipped pair is separated, and a separated pair's
    /// answer does not depend on its geometry (see [`WheelContact::out_of_reach`]).
    pub fn set_broadphase(&mut self, on: bool) -> &mut Self {
        self.broadphase = on;
        self
    }

    /// Turns on (the default) or off the adoption, by a rate evaluation, of the pairs the
    /// after-step stage located at exactly the evaluation's inputs. Either way the numbers are
    /// the same bit for bit: locating a pair is a pure function of the inputs its key holds
    /// ([`crate::located_key`]).
    pub fn set_adoption(&mut self, on: bool) -> &mut Self {
        self.adoption = on;
        self
    }

    /// Whether the pair is surely separated at the wheel pose `x_ws`: E is bounded, its
    /// bounding sphere and the wheel's are more than [`BROADPHASE_MARGIN_M`] apart, and the
    /// pair's contact coordinates are not states (projection tracking, whose closest pair is a
    /// function of the pose alone). Such a pair's answer is the separated one: no force, no
    /// spring rates, the springs' stored energy, whatever its closest pair.
    fn out_of_reach(&self, p: &Pair, x_ws: &Pose) -> bool {
        let Some(bound_m) = p.bound_m else {
            return false;
        };
        let gap = (x_ws.translation - p.x_we.translation).norm() - bound_m - self.wheel_bound_m;
        p.coords_offset.is_none() && gap > BROADPHASE_MARGIN_M
    }

    /// The interaction of a separated pair: the model at no penetration with the pair's spring
    /// extensions, exactly what it gives at any separation (it reads the penetration only
    /// through `z > 0`).
    fn separated(&self, p: &Pair, states: ComponentStates<'_>) -> InteractionOutput {
        let y = p.state_offset.map_or([0.0; 2], |o| {
            [states.continuous[o], states.continuous[o + 1]]
        });
        let input = ContactInput {
            radius_m: self.radius_m,
            width_m: self.width_m,
            ..ContactInput::default()
        };
        let state = WheelState {
            spring_extension_m: y,
            memory: SoilMemory::default(),
        };
        p.interaction.evaluate(&input, y, &state)
    }

    /// Finds every pair's closest pair at the configuration `q0` (the initial-contact search,
    /// seed eq. 3 / B.17), so that [`Component::initial_states`] starts kinematics tracking
    /// from it. Without this call the coordinates are seeded after the first step instead
    /// (see [`crate::tracked_coords`]). Projection tracking does not need it.
    pub fn initialize(&mut self, model: &Model, q0: &DVector<f64>) -> Result<(), ContactError> {
        if q0.len() != model.nq() || q0.iter().any(|x| !x.is_finite()) {
            return Err(ContactError::invalid(
                format!("{}.initial_q", self.name),
                format!(
                    "must be {} finite numbers, got {} ({} non-finite)",
                    model.nq(),
                    q0.len(),
                    q0.iter().filter(|x| !x.is_finite()).count()
                ),
            ));
        }
        let mut ws = Workspace::new(model);
        mb::forward_kinematics(model, q0, &mut ws);
        let x_ws = self.port.pose(&ws);
        for p in &mut self.pairs {
            let x_es = p.x_ew * x_ws; // B.18
            let sol = initial_contact(&*p.surface, &self.wheel, &x_es, &self.search).map_err(
                |source| ContactError::Geometry {
                    context: format!("{} against {}", self.name, p.label),
                    source,
                },
            )?;
            p.initial = Some(sol.coords);
        }
        Ok(())
    }

    /// Assigns each pair its spring and coordinate state blocks and its warm-start block; what
    /// was located under the old layout is dropped.
    fn layout_states(&mut self) {
        self.adopted = vec![AdoptedPair::default(); self.pairs.len()];
        let mut next = 0;
        for (k, p) in self.pairs.iter_mut().enumerate() {
            p.warm_offset = k * COORD_STATES;
            p.state_offset = p.interaction.has_springs().then_some(next);
            if p.state_offset.is_some() {
                next += 2;
            }
            p.coords_offset = (self.tracking == TrackingMethod::Kinematics).then_some(next);
            if p.coords_offset.is_some() {
                next += COORD_STATES;
            }
        }
        self.n_states = next;
    }

    /// The wheel's frame port (at its centre, z along the axle).
    pub fn port(&self) -> &FramePort {
        &self.port
    }

    /// Reads every pair at the state in `view` (pure: nothing is stored).
    pub fn read(
        &self,
        view: &MechanismView<'_>,
        states: ComponentStates<'_>,
    ) -> Result<Vec<PairReading>, ContactError> {
        let mut out = Vec::with_capacity(self.pairs.len());
        self.read_into(view, states, &mut out)?;
        Ok(out)
    }

    /// Reads every pair as at the start of a run: continuous states `continuous`, the initial
    /// warm starts and no terrain memory (for inspection and tests).
    pub fn read_fresh(
        &self,
        view: &MechanismView<'_>,
        continuous: &[f64],
    ) -> Result<Vec<PairReading>, ContactError> {
        let mut discrete = vec![0.0; self.n_discrete()];
        self.initial_discrete(&mut discrete);
        let terrain = TerrainState::default();
        self.read(
            view,
            ComponentStates {
                continuous,
                discrete: &discrete,
                terrain: &terrain,
                inputs: &[],
            },
        )
    }

    /// [`WheelContact::read`] into `out` (cleared first), reusing its storage.
    fn read_into(
        &self,
        view: &MechanismView<'_>,
        states: ComponentStates<'_>,
        out: &mut Vec<PairReading>,
    ) -> Result<(), ContactError> {
        out.clear();
        let x_ws = self.port.pose(view.ws);
        let v_wb_w = *view.ws.body_twist(self.port.body);
        for (k, p) in self.pairs.iter().enumerate() {
            out.push(self.read_pair(k, p, &x_ws, &v_wb_w, states)?);
        }
        Ok(())
    }

    /// The closest pair at `x_es`, and how it depended on the warm start in `discrete`.
    fn closest_pair(
        &self,
        p: &Pair,
        x_es: &Pose,
        discrete: &[f64],
        known: Option<&FootJet>,
    ) -> Result<(ContactSolution, WarmUse, Option<FootJet>), GeometryError> {
        let warm = tracked_coords::read(&discrete[p.warm_offset..p.warm_offset + COORD_STATES]);
        // A sphere wheel's closest pair is its centre's projection (in closed form on a plane):
        // the projection's answer at a fraction of the cost.
        let warm_uv1 = warm.map(|w| w.uv1);
        if let Some(Ok((solved, settled, jet))) = sphere_contact_with(
            &p.surface,
            &self.wheel,
            x_es,
            warm_uv1,
            known,
            &self.projection,
        ) {
            let warm_use = if foot_in_closed_form(&p.surface) {
                WarmUse::Unread
            } else if settled {
                WarmUse::Settled
            } else {
                WarmUse::Read
            };
            return Ok((solved, warm_use, jet));
        }
        // From here on the path taken depends on the warm start, if only on its absence.
        let global = || initial_contact(&*p.surface, &self.wheel, x_es, &self.search);
        // Before the first accepted step the closest pair at the initial pose is the warm
        // start: the global search costs milliseconds, a projection microseconds.
        let Some(w) = warm else {
            return global().map(|s| (s, WarmUse::Read, None));
        };
        // A sphere wheel came here because its Newton foot failed, which may depend on the
        // warm start; for other wheels (and on planes) the shortcut declined whatever it was.
        let declined_anyway =
            !matches!(self.wheel, WheelSurface::Sphere(_)) || foot_in_closed_form(&p.surface);
        match project_settled(
            &*p.surface,
            &self.wheel,
            x_es,
            w.uv1,
            w.uv2,
            &self.projection,
        ) {
            Ok((s, true)) if declined_anyway => Ok((s, WarmUse::Settled, None)),
            Ok((s, _)) => Ok((s, WarmUse::Read, None)),
            // A lost track (a jump across a ridge, a parameter at its domain edge) falls back
            // to the global search, which is again a function of the pose alone.
            Err(_) => global().map(|s| (s, WarmUse::Read, None)),
        }
    }

    /// The blocks of `states` pair `p` is located from: its warm start if `warm_read`, and its
    /// tracked coordinates with kinematics tracking.
    fn key_blocks<'s>(
        p: &Pair,
        states: &ComponentStates<'s>,
        warm_read: bool,
    ) -> (Option<&'s [f64]>, Option<&'s [f64]>) {
        let w = p.warm_offset;
        let (discrete, continuous) = (states.discrete, states.continuous);
        (
            warm_read.then(|| &discrete[w..w + COORD_STATES]),
            p.coords_offset.map(|o| &continuous[o..o + COORD_STATES]),
        )
    }

    /// Pair `k` (`p`) as the after-step stage located it, if that was from exactly these
    /// inputs.
    fn adopted_pair(
        &self,
        k: usize,
        p: &Pair,
        x_ws: &Pose,
        v_wb_w: &Twist,
        states: ComponentStates<'_>,
    ) -> Option<&Located> {
        let AdoptedPair { key, at, valid } = &self.adopted[k];
        if !(*valid && self.adoption) {
            return None;
        }
        let (warm, tracked) = Self::key_blocks(p, &states, at.warm != WarmUse::Unread);
        key.matches(x_ws, v_wb_w, warm, tracked).then_some(at)
    }

    /// How many times a pair's contact geometry has been solved in rate evaluations, samples
    /// and after-steps; a pair adopted from the after-step stage, or skipped by the broadphase,
    /// is not counted.
    pub fn geometry_solves(&self) -> u64 {
        self.solves
    }

    /// Where the pair touches and how the wheel moves there, into `out`: the contact
    /// coordinates, the contact kinematics and the model input, without the model's forces.
    /// `known` is a terrain jet the closest pair may read (the last after-step's, `Located`).
    fn locate_pair(
        &self,
        p: &Pair,
        x_ws: &Pose,
        v_wb_w: &Twist,
        states: ComponentStates<'_>,
        known: Option<&FootJet>,
        out: &mut Located,
    ) -> Result<(), ContactError> {
        let geo = |source| ContactError::Geometry {
            context: format!("{} against {}", self.name, p.label),
            source,
        };
        let x_es = p.x_ew * *x_ws; // B.18
        let tracked = p
            .coords_offset
            .and_then(|o| tracked_coords::read(&states.continuous[o..o + COORD_STATES]));
        // The environment's outward normal and Gauss x axis at its point: a projection has just
        // computed them (its solution's frame 1); tracked coordinates need them evaluated.
        let (coords, env_frame, warm, wheel_point_s, foot_jet) = match tracked {
            Some(c) => {
                let g1 = roverdyn_geometry::LocalGeometry::outward(&*p.surface, c.uv1[0], c.uv1[1])
                    .map_err(geo)?;
                (c, g1.frame, WarmUse::Unread, None, None)
            }
            None => {
                let (s, warm, jet) = self
                    .closest_pair(p, &x_es, states.discrete, known)
                    .map_err(geo)?;
                (
                    s.coords,
                    *s.frame1.rotation.matrix(),
                    warm,
                    s.point2_own,
                    jet,
                )
            }
        };
        // A closed form (a sphere on a plane) has the wheel's point already, as the wheel
        // forms it: its sines are not taken again.
        let wheel_point_s =
            wheel_point_s.unwrap_or_else(|| self.wheel.point(coords.uv2[0], coords.uv2[1]));
        let wheel_point_w = x_ws.transform_point(&Vector3::from(wheel_point_s));
        let normal_w = p.x_we.transform_vector(&env_frame.column(2).into_owned());
        let env_x_w = p.x_we.transform_vector(&env_frame.column(0).into_owned());
        let axle_w = x_ws.transform_vector(&Vector3::z());
        let kin = contact_kinematics(
            &x_ws.translation,
            &wheel_point_w,
            &normal_w,
            &env_x_w,
            &axle_w,
            coords.distance_m,
            v_wb_w,
        );
        let v = kin.twist_c.linear();
        let input = ContactInput {
            penetration_m: kin.penetration_m,
            penetration_rate_m_per_s: kin.penetration_rate_m_per_s,
            slip_velocity_m_per_s: [v.x, v.y],
            spin_rate_rad_per_s: kin.spin_rate_rad_per_s,
            forward_speed_m_per_s: kin.forward_speed_m_per_s,
            radius_m: self.radius_m,
            width_m: self.width_m,
        };
        *out = Located {
            coords,
            kinematics: kin,
            input,
            warm,
            foot_jet,
        };
        Ok(())
    }

    /// Pair `k` (`p`) located and its model evaluated; the closest pair may read the terrain
    /// jet the last after-step kept for it (a pure function of the parameters' bits).
    fn read_pair(
        &self,
        k: usize,
        p: &Pair,
        x_ws: &Pose,
        v_wb_w: &Twist,
        states: ComponentStates<'_>,
    ) -> Result<PairReading, ContactError> {
        let mut located = Located::default();
        let known = self.adopted.get(k).and_then(|s| s.at.foot_jet.as_ref());
        self.locate_pair(p, x_ws, v_wb_w, states, known, &mut located)?;
        Ok(self.interact(p, &located, states))
    }

    /// The pair's interaction model at a located contact: its forces and the wrench they make.
    fn interact(&self, p: &Pair, located: &Located, states: ComponentStates<'_>) -> PairReading {
        let Located {
            coords,
            kinematics: kin,
            input,
            ..
        } = *located;
        let y = spring_extensions(p, states);
        let memory = match (&p.memory, &states.terrain.ruts) {
            (Some(u), Some(map)) if kin.penetration_m > 0.0 => SoilMemory {
                max_sinkage_m: map.read(u.user, &self.patch_ahead(&kin)),
            },
            _ => SoilMemory::default(),
        };
        let state = WheelState {
            spring_extension_m: y,
            memory,
        };
        let out = p.interaction.evaluate(&input, y, &state);
        let in_contact = kin.penetration_m > 0.0;
        let f = out.output.force_n;
        // The axle moment is a couple about the axle; in C its direction is R_CW a.
        let a_c = kin.x_wc.rotation.inverse() * kin.axle_w;
        let wrench_c = Wrench::new(
            a_c * out.output.axle_moment_nm,
            Vector3::new(f[0], f[1], f[2]),
        );
        PairReading {
            coords,
            kinematics: kin,
            input,
            interaction: out,
            wrench_w: kin.x_wc.ad_wrench(&wrench_c),
            in_contact,
            rut_depth_m: memory.max_sinkage_m,
        }
    }

    /// The patch a rolling wheel is about to compress: from the contact point along the
    /// direction of travel to the entry point, `√(2 r z − z²)` ahead (the front arc's
    /// horizontal extent at sinkage z), across the rim's width. At rest it shrinks to the
    /// line under the contact point.
    fn patch_ahead(&self, kin: &ContactKinematics) -> Footprint {
        let z = kin.penetration_m.clamp(0.0, self.radius_m);
        let v = kin.forward_speed_m_per_s;
        let travel = if v.abs() > self.rest_speed_m_per_s {
            v.signum()
        } else {
            0.0
        };
        let arc = (2.0 * self.radius_m * z - z * z).max(0.0).sqrt();
        Footprint {
            length_m: travel * arc,
            ..contact_line(self.width_m, kin)
        }
    }

    /// Kinematics tracking: the rates of every seeded coordinate block from the generalised
    /// contact equations, for the relative twist of the wheel w.r.t. each surface,
    /// `V_ES_E = Ad(X_EW) V_WB_W` (B.19; the surfaces are fixed and S is rigid on B).
    fn coordinate_rates(
        &self,
        v_wb_w: &Twist,
        states: &[f64],
        rates: &mut [f64],
    ) -> Result<(), GeometryError> {
        for p in &self.pairs {
            let Some(o) = p.coords_offset else { continue };
            let out = &mut rates[o..o + COORD_STATES];
            match tracked_coords::read(&states[o..o + COORD_STATES]) {
                Some(c) => {
                    let v_es_e = p.x_we.ad_twist_inv(v_wb_w);
                    let r = contact_rate(&*p.surface, &self.wheel, &c, &v_es_e)?;
                    tracked_coords::write_rate(&r, out);
                }
                None => out.fill(0.0),
            }
        }
        Ok(())
    }

    fn signal_count(&self) -> usize {
        self.pairs
            .iter()
            .map(|p| PAIR_SIGNALS.len() + usize::from(p.memory.is_some()))
            .sum()
    }

    fn slip_signals(&self, r: &PairReading) -> (f64, f64) {
        let k = &r.kinematics;
        let v = k.forward_speed_m_per_s;
        let u = k.spin_rate_rad_per_s * self.radius_m;
        let slip = slip_ratio(v, u, self.rest_speed_m_per_s);
        let lat = k.lateral_speed_m_per_s;
        let angle = if v.abs() < self.rest_speed_m_per_s && lat.abs() < self.rest_speed_m_per_s {
            0.0
        } else {
            lat.atan2(v.abs())
        };
        (slip, angle)
    }
}

/// The damper of a pair in contact, on the wheel `body` centred at `centre_w`: the
/// interaction's slopes in the velocity of the wheel's point at C and its spin
/// ([`InteractionModel::damper`]), as a body damper.
fn contact_damper(
    body: BodyId,
    p: &Pair,
    r: &PairReading,
    y: [f64; 2],
    centre_w: &Vector3<f64>,
) -> BodyDamper {
    let kin = &r.kinematics;
    let state = WheelState {
        spring_extension_m: y,
        memory: SoilMemory {
            max_sinkage_m: r.rut_depth_m,
        },
    };
    let lever = contact_damper::spin_lever_m(&kin.x_wc, &kin.axle_w, centre_w);
    let k = p
        .interaction
        .damper(&r.input, &state, &r.interaction, lever);
    contact_damper::body_damper(body, &kin.x_wc, &kin.axle_w, &k)
}

/// A pair's spring extensions from the state ([0, 0] for a law without springs).
fn spring_extensions(p: &Pair, states: ComponentStates<'_>) -> [f64; 2] {
    p.state_offset.map_or([0.0; 2], |o| {
        [states.continuous[o], states.continuous[o + 1]]
    })
}

/// The line across a rim of width `width_m` under the contact point, where the accepted
/// sinkage is recorded.
fn contact_line(width_m: f64, kin: &ContactKinematics) -> Footprint {
    let p = kin.x_wc.translation;
    let h = kin.x_wc.rotation * Vector3::x();
    let hn = h.x.hypot(h.y);
    // A heading along the vertical (wheel on a wall) has no (x, y) direction: take x.
    let heading = if hn > 1e-9 {
        [h.x / hn, h.y / hn]
    } else {
        [1.0, 0.0]
    };
    Footprint {
        origin_m: [p.x, p.y],
        heading,
        length_m: 0.0,
        width_m,
    }
}

impl WheelContact {
    /// The evaluation shared by `evaluate` (the pairs within reach) and `sample` (every pair,
    /// whose readings it leaves in the readings buffer if `keep_readings`: a rate evaluation
    /// does not copy them): writes the rates and the wheel's wrench, and returns the power
    /// terms. On a geometry failure the step is poisoned
    /// (non-finite rates and wrench) and the error kept.
    fn evaluate_into_readings(
        &mut self,
        view: &MechanismView<'_>,
        states: ComponentStates<'_>,
        rates: &mut [f64],
        efforts: &mut PortEfforts,
        reach: Reach,
        keep_readings: bool,
    ) -> Result<ComponentPower, ComponentPower> {
        let x_ws = self.port.pose(view.ws);
        let v_wb_w = *view.ws.body_twist(self.port.body);
        if let Err(e) = self.coordinate_rates(&v_wb_w, states.continuous, rates) {
            // A singular relative curvature or a parameter off its domain: as below.
            self.error.get_or_insert_with(|| e.to_string());
            rates.fill(f64::NAN);
        }
        let mut readings = std::mem::take(&mut self.readings);
        readings.clear();
        let mut total = Wrench::zero();
        let mut stored_power = 0.0;
        let mut solves = 0;
        for (k, p) in self.pairs.iter().enumerate() {
            let (wrench_w, interaction) = if reach == Reach::Near && self.out_of_reach(p, &x_ws) {
                // +0 and −0 wrenches add alike to a sum that starts at +0.
                (Wrench::zero(), self.separated(p, states))
            } else {
                let reading = match self.adopted_pair(k, p, &x_ws, &v_wb_w, states) {
                    Some(at) => Ok(self.interact(p, at, states)),
                    None => {
                        solves += 1;
                        self.read_pair(k, p, &x_ws, &v_wb_w, states)
                    }
                };
                match reading {
                    Ok(r) => {
                        if r.in_contact && efforts.dampers_requested() {
                            let y = spring_extensions(p, states);
                            let d = contact_damper(self.port.body, p, &r, y, &x_ws.translation);
                            efforts.dampers.push(d);
                        }
                        if keep_readings {
                            readings.push(r);
                        }
                        (r.wrench_w, r.interaction)
                    }
                    Err(e) => {
                        self.readings = readings;
                        self.solves += solves;
                        return Err(self.poison(&e, rates, efforts));
                    }
                }
            };
            total += wrench_w;
            stored_power += interaction.stored_power_w;
            if let Some(o) = p.state_offset {
                rates[o] = interaction.extension_rate_m_per_s[0];
                rates[o + 1] = interaction.extension_rate_m_per_s[1];
            }
        }
        self.readings = readings;
        self.solves += solves;
        // The 1-junction at the wheel port: the pairs' wrenches add (seed §4).
        efforts.wrenches.push(ExternalWrench {
            port: self.port,
            wrench: total,
            expressed: Expressed::World,
        });
        let port_power = total.power(&v_wb_w);
        Ok(ComponentPower {
            supplied_w: 0.0,
            dissipated_w: -port_power - stored_power,
        })
    }

    /// Lost contact geometry cannot be recovered inside a rate evaluation: poisons the step
    /// (non-finite rates and wrench) so the simulator's health check stops the run, and keeps
    /// the error.
    fn poison(
        &mut self,
        e: &ContactError,
        rates: &mut [f64],
        efforts: &mut PortEfforts,
    ) -> ComponentPower {
        self.error.get_or_insert_with(|| e.to_string());
        rates.fill(f64::NAN);
        efforts.wrenches.push(ExternalWrench {
            port: self.port,
            wrench: Wrench::new(Vector3::repeat(f64::NAN), Vector3::repeat(f64::NAN)),
            expressed: Expressed::World,
        });
        ComponentPower {
            supplied_w: 0.0,
            dissipated_w: f64::NAN,
        }
    }

    /// Appends the signals of `readings` to `out`, in [`Component::signal_names`] order.
    fn push_signals(&self, readings: &[PairReading], out: &mut Vec<f64>) {
        for (pair, r) in self.pairs.iter().zip(readings) {
            let f = r.interaction.output.force_n;
            let (slip, angle) = self.slip_signals(r);
            let p = r.kinematics.x_wc.translation;
            // The environment's port receives the opposite wrench at the same point: −f and −m a.
            let f_w = r.kinematics.x_wc.rotation * Vector3::new(f[0], f[1], f[2]);
            let m_w = r.kinematics.axle_w * r.interaction.output.axle_moment_nm;
            out.extend([
                f64::from(u8::from(r.in_contact)),
                f[2],
                f[0],
                f[1],
                r.interaction.output.axle_moment_nm,
                r.kinematics.penetration_m,
                r.interaction.output.sinkage_m,
                slip,
                angle,
                p.x,
                p.y,
                p.z,
                -f_w.x,
                -f_w.y,
                -f_w.z,
                -m_w.x,
                -m_w.y,
                -m_w.z,
                r.interaction.stored_energy_j,
            ]);
            if pair.memory.is_some() {
                out.push(r.rut_depth_m);
            }
        }
    }
}

impl Component for WheelContact {
    fn name(&self) -> &str {
        &self.name
    }

    fn ports(&self) -> Vec<PortUse> {
        vec![PortUse::frame_wrench(self.body_name.clone())]
    }

    fn stage(&self) -> ComponentStage {
        ComponentStage::Contacts
    }

    fn n_states(&self) -> usize {
        self.n_states
    }

    fn initial_states(&self, out: &mut [f64]) {
        out.fill(0.0);
        for p in &self.pairs {
            if let Some(o) = p.coords_offset {
                let block = &mut out[o..o + COORD_STATES];
                match &p.initial {
                    Some(c) => tracked_coords::write(c, block),
                    None => tracked_coords::clear(block),
                }
            }
        }
    }

    fn n_discrete(&self) -> usize {
        self.pairs.len() * COORD_STATES
    }

    /// Each pair's warm start: the closest pair at the initial pose if
    /// [`WheelContact::initialize`] found it, else none (the first evaluation searches).
    fn initial_discrete(&self, out: &mut [f64]) {
        for p in &self.pairs {
            let block = &mut out[p.warm_offset..p.warm_offset + COORD_STATES];
            match &p.initial {
                Some(c) => tracked_coords::write(c, block),
                None => tracked_coords::clear(block),
            }
        }
    }

    fn prepare_terrain(&self, terrain: &mut TerrainState) -> Result<(), String> {
        for u in self.pairs.iter().filter_map(|p| p.memory) {
            terrain.require_ruts(u.cell_m, u.user)?;
        }
        Ok(())
    }

    fn take_error(&mut self) -> Option<String> {
        self.error.take()
    }

    fn evaluate(
        &mut self,
        view: &MechanismView<'_>,
        states: ComponentStates<'_>,
        rates: &mut [f64],
        efforts: &mut PortEfforts,
    ) -> ComponentPower {
        let reach = if self.broadphase {
            Reach::Near
        } else {
            Reach::All
        };
        match self.evaluate_into_readings(view, states, rates, efforts, reach, false) {
            Ok(p) | Err(p) => p,
        }
    }

    fn stored_energy(&self, view: &MechanismView<'_>, states: ComponentStates<'_>) -> f64 {
        stored_energy_or_nan(self.read(view, states))
    }

    fn after_step(&mut self, view: &MechanismView<'_>, states: ComponentStatesMut<'_>) -> f64 {
        let x_ws = self.port.pose(view.ws);
        let v_wb_w = *view.ws.body_twist(self.port.body);
        // Only a pair that marks a terrain memory needs the model's answer (its sinkage); the
        // others need where they touch and the spring input.
        let mut sinkages = std::mem::take(&mut self.sinkages);
        let mut adopted = std::mem::take(&mut self.adopted);
        sinkages.clear();
        self.solves += self.pairs.len() as u64;
        for (p, slot) in self.pairs.iter().zip(adopted.iter_mut()) {
            // The last after-step's jet, kept beside the warm start it wrote.
            let known = slot.at.foot_jet;
            let located = self.locate_pair(
                p,
                &x_ws,
                &v_wb_w,
                states.as_ref(),
                known.as_ref(),
                &mut slot.at,
            );
            if located.is_err() {
                adopted.iter_mut().for_each(|s| s.valid = false);
                self.sinkages = sinkages;
                self.adopted = adopted;
                return f64::NAN;
            }
            let at = &slot.at;
            // Keyed by the state before this update; a settled pair's warm start is the one
            // written below (see there).
            let (warm, tracked) = Self::key_blocks(p, &states.as_ref(), at.warm == WarmUse::Read);
            slot.key = LocatedKey::new(&x_ws, &v_wb_w, warm, tracked);
            slot.valid = true;
            let sinkage = p.memory.as_ref().and_then(|_| {
                let r = self.interact(p, at, states.as_ref());
                r.in_contact.then_some(r.interaction.output.sinkage_m)
            });
            sinkages.push(sinkage);
        }
        let ComponentStatesMut {
            continuous,
            discrete,
            terrain,
            ..
        } = states;
        let mut released = 0.0;
        // Every slot was just filled.
        for ((p, sinkage), slot) in self.pairs.iter().zip(&sinkages).zip(adopted.iter_mut()) {
            let AdoptedPair { key, at: r, .. } = slot;
            let warm = &mut discrete[p.warm_offset..p.warm_offset + COORD_STATES];
            tracked_coords::write(&r.coords, warm);
            if r.warm == WarmUse::Settled {
                // Located again from the warm start just written, the pair would be found
                // where it is: the next evaluation adopts it under that warm start. A pair
                // that read it otherwise is adopted only under the old one (a wheel at rest).
                *key = key.with_warm(warm);
            }
            if let (Some(u), Some(map)) = (&p.memory, terrain.ruts.as_mut()) {
                // The accepted sinkage marks the cells under the contact; leaving cells commits
                // them (no stored energy changes: see `terrain_state`).
                let line = sinkage.map(|_| contact_line(self.width_m, &r.kinematics));
                map.record(u.user, line.as_ref(), sinkage.unwrap_or(0.0));
            }
            if let Some(o) = p.coords_offset {
                // Seeds an unseeded block with the closest pair just found (a no-op rewrite of
                // a seeded one). The coordinates store no energy, so nothing is released.
                tracked_coords::write(&r.coords, &mut continuous[o..o + COORD_STATES]);
            }
            if let Some(o) = p.state_offset {
                let mut y = [continuous[o], continuous[o + 1]];
                released += p.interaction.after_step(&r.input, &mut y);
                continuous[o] = y[0];
                continuous[o + 1] = y[1];
            }
        }
        self.sinkages = sinkages;
        self.adopted = adopted;
        released
    }

    fn signal_names(&self) -> Vec<String> {
        // A pair with terrain memory adds `rut_depth_m` (columns without a memory are unchanged).
        self.pairs
            .iter()
            .flat_map(|p| {
                PAIR_SIGNALS
                    .iter()
                    .copied()
                    .chain(p.memory.as_ref().map(|_| "rut_depth_m"))
                    .map(move |s| format!("{}.{s}", p.label))
            })
            .collect()
    }

    fn signals(&self, view: &MechanismView<'_>, states: ComponentStates<'_>, out: &mut Vec<f64>) {
        push_signals_or_nan(
            self.read(view, states),
            self.signal_count(),
            |r, out| self.push_signals(r, out),
            out,
        );
    }

    /// One read of every pair gives the efforts, the power, the stored energy and the signals.
    fn sample(
        &mut self,
        view: &MechanismView<'_>,
        states: ComponentStates<'_>,
        rates: &mut [f64],
        efforts: &mut PortEfforts,
        signals: &mut Vec<f64>,
    ) -> ComponentSample {
        let outcome = self.evaluate_into_readings(view, states, rates, efforts, Reach::All, true);
        sample_readings(
            outcome,
            &self.readings,
            self.signal_count(),
            |r, out| self.push_signals(r, out),
            signals,
        )
    }
}
