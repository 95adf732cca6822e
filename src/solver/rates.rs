//! The two pair passes of a step, as orchestration of the terms in [`crate::terms`]: the midpoint
//! rates (continuity, δ-SPH, material state) and the forces (equation of state, wall values,
//! stresses, accelerations). Each particle visits its neighbours once per sum, in slot order, and
//! the pair's geometry is computed once for all the terms of that sum.

use rayon::prelude::*;

use super::{Simulation, WallContinuity, WallViscosity};
use crate::boundary::PeriodicBox;
use crate::dim::{Tensor, Vector};
use crate::kernel::Kernel;
use crate::material::LocalFlow;
use crate::neighbour::NeighbourList;
use crate::status::LifeStatus;
use crate::terms::adami_wall::FluidSums;
use crate::terms::velocity_gradient::{correction_matrix, velocity_gradient, SolidOnly};
use crate::terms::{
    continuity, delta_sph, fluid_solid, hourglass, morris_viscosity, open_boundary_pressure, pressure,
    ArtificialViscosity, MatInfo, MorrisViscosity, OpenZones, PairContext, PairForce, PairGeometry, WallRepulsion,
};

/// Cuts the named fields of a [`FluidPass`] to the store's length `n`: one bounds check per
/// neighbour then covers every field.
macro_rules! cut {
    ($pass:ident, $n:ident; $($field:ident),*) => {
        let $n = $pass.pos.len();
        $(let $field = &$pass.$field[..$n];)*
    };
}

/// Calls a pass method monomorphised for a periodic box or none and for one material or
/// several, so that its loop carries no test of either.
macro_rules! specialised {
    ($periodic:expr, $one_material:expr, $pass:ident . $method:ident ( $($arg:expr),* )) => {
        match ($periodic, $one_material) {
            (false, true) => $pass.$method::<false, true>($($arg),*),
            (false, false) => $pass.$method::<false, false>($($arg),*),
            (true, true) => $pass.$method::<true, true>($($arg),*),
            (true, false) => $pass.$method::<true, false>($($arg),*),
        }
    };
}

impl<const D: usize, K: Kernel<D>> Simulation<D, K> {
    /// Density rate (continuity + δ-SPH) and material-state rate from the half-step velocities at
    /// the midpoint configuration `x + dt/2 · v`, using the neighbour lists of the step start.
    pub(super) fn midpoint_rates(&mut self, dt: f64) {
        let offset = 0.5 * dt;
        let n = self.particles.len();
        let support = self.kernel.support();
        let pb = self.periodic;
        let delta = self.terms.density_diffusion.map(|d| d.delta);
        let correct = self.terms.gradient_correction.is_some();
        let mirrored = self.params.wall_continuity == WallContinuity::Mirrored;
        let kernel = &self.kernel;
        let mat: &[MatInfo] = &self.mat;
        let materials = &self.materials;
        let nl = &self.neighbours;
        let any_state = mat.iter().any(|m| m.state || m.solid);
        let f = self.particles.fields();
        let (pos, vel, rho, mass, h, status, material, alive, state) =
            (&*f.pos, &*f.vel, &*f.rho, f.mass, f.h, f.status, f.material, f.alive, &*f.stress);
        if !any_state {
            let fp = FluidPass { kernel, support, pb, nl, mat, pos, vel, rho, mass, h, status, material };
            let (one_material, periodic) = (materials.len() == 1, pb.any());
            f.drho.par_iter_mut().enumerate().for_each(|(i, dr)| {
                *dr = if alive[i] && status[i].is_integrated() {
                    specialised!(periodic, one_material, fp.density_rate(i, offset, delta, mirrored))
                } else {
                    0.0
                };
            });
            f.dstress.par_iter_mut().for_each(|ds| *ds = Tensor::zeros());
            return;
        }
        // Velocity seen by neighbours (read by the velocity gradient of a state): walls and
        // mothers keep their dummy velocity from the last force pass.
        let seen = &mut self.vel_seen;
        seen.resize(n, Vector::zeros());
        seen.par_iter_mut().enumerate().for_each(|(i, s)| {
            if !status[i].is_wall_like() {
                *s = vel[i];
            }
        });
        let seen = &*seen;
        // The state rate only where the store carries a state (some material has one).
        let rate_of = |i: usize, dr: &mut f64, mut ds: Option<&mut Tensor<D>>| {
            *dr = 0.0;
            if let Some(ds) = ds.as_deref_mut() {
                *ds = Tensor::zeros();
            }
            // Fixed particles keep their position, not their state: a clamped part of a solid is
            // still strained by its free neighbours and must carry the bending stress.
            if !alive[i] || !status[i].is_integrated() {
                return;
            }
            let mi = &mat[material[i]];
            let ri = rho[i];
            let mut drho = 0.0;
            for j in nl.of(i) {
                let j = j as usize;
                if status[j].is_marker() || (mi.solid && !mat[material[j]].solid) {
                    continue;
                }
                let r = pb.min_image(pos[i] - pos[j] + (vel[i] - vel[j]) * offset);
                let Some(g) = PairGeometry::new(kernel, support, r, h[i], h[j]) else {
                    continue;
                };
                let same = material[j] == material[i];
                let v_ij = if mirrored && status[j] == LifeStatus::Wall && !mi.solid {
                    (vel[i] - vel[j]) * 2.0
                } else {
                    vel[i] - vel[j]
                };
                drho += continuity::rate(&g, continuity::weight(same, ri, mass[j], rho[j]), v_ij);
                if let Some(delta) = delta {
                    if same && status[j].is_fluid_like() {
                        drho += delta_sph::rate(&g, delta, mi.c0, ri, rho[j], mass[j]);
                    }
                }
            }
            *dr = drho;
            if mi.state {
                let solid = mi.solid.then_some(SolidOnly { mat, material });
                let l =
                    velocity_gradient(i, kernel, nl, &pb, pos, vel, seen, rho, mass, h, status, offset, correct, solid);
                // Midpoint in the state as well: forward Euler on the rotation terms of an
                // objective rate would grow |S| by (ω dt)² every step.
                let mat_i = &materials[material[i]];
                let half = state[i] + mat_i.state_rate(&l, &state[i]) * offset;
                if let Some(ds) = ds {
                    *ds = mat_i.state_rate(&l, &half);
                }
                if correct && mi.solid {
                    // The pressure of a solid carries most of its stiffness (K > G): near a free
                    // surface the plain SPH divergence misses the truncated part of the support
                    // and would soften the outer fibres that carry the bending load.
                    *dr = -ri * l.trace();
                }
            }
        };
        if f.dstress.is_empty() {
            f.drho.par_iter_mut().enumerate().for_each(|(i, dr)| rate_of(i, dr, None));
        } else {
            f.drho
                .par_iter_mut()
                .zip(f.dstress.par_iter_mut())
                .enumerate()
                .for_each(|(i, (dr, ds))| rate_of(i, dr, Some(ds)));
        }
    }

    /// Pressure (equation of state), wall dummy values (Adami et al. 2012), extra stress and
    /// accelerations at the current configuration.
    pub(super) fn forces(&mut self) {
        let n = self.particles.len();
        let support = self.kernel.support();
        let g = self.params.body_force;
        let pb = self.periodic;
        let kernel = &self.kernel;
        let mat: &[MatInfo] = &self.mat;
        let materials = &self.materials;
        let nl = &self.neighbours;
        let any_solid = mat.iter().any(|m| m.solid);
        let any_grad = mat.iter().any(|m| m.needs_grad);
        // Dying particles keep the extra stress they had: only a material with one gives any.
        let any_tau = any_solid || any_grad || mat.iter().any(|m| m.state);
        let av = self.terms.artificial_viscosity;
        let lj = self.terms.wall_repulsion;
        let morris = self.terms.morris_viscosity;
        let open_pressure = self.terms.open_boundary_pressure.map(|t| t.zones);
        let var_mu = mat.iter().any(|m| m.variable_mu);
        // The solids' terms, where there are solids.
        let a_s = self.terms.artificial_stress.filter(|_| any_solid);
        let hg = self.terms.hourglass_control.filter(|_| any_solid);
        let correct = self.terms.gradient_correction.is_some();
        let per_pair = self.params.wall_viscosity == WallViscosity::PerPair;
        let user = &self.pair_forces;
        let f = self.particles.fields();
        let (pos, vel, mass, h, status, material, alive, fixed, x0) =
            (&*f.pos, &*f.vel, f.mass, f.h, f.status, f.material, f.alive, f.fixed, f.init_pos);

        // Without solids and with the dummy velocity used for every pair, the walls' dummy
        // velocity stands in their velocity's place for the momentum pass (their own is kept
        // beside and put back after it), so the pairs read one velocity array, not a copy of it.
        let in_place = !any_tau && !per_pair && !var_mu;

        // Equation of state for integrated particles; dying keep their frozen pressure. In the
        // same loop, p/ρ² once per particle rather than once per pair (walls' again below, after
        // their extrapolation) and the velocity neighbours see (walls' below).
        let seen = &mut self.vel_seen;
        let prs = &mut self.prs;
        prs.resize(n, 0.0);
        let eos = |i: usize, pi: &mut f64, q: &mut f64| {
            let ri = f.rho[i];
            if alive[i] && status[i].is_integrated() {
                *pi = materials[material[i]].pressure(ri);
            }
            *q = *pi / (ri * ri);
        };
        if in_place {
            seen.clear();
            f.p.par_iter_mut().zip(prs.par_iter_mut()).enumerate().for_each(|(i, (pi, q))| eos(i, pi, q));
        } else {
            seen.resize(n, Vector::zeros());
            f.p.par_iter_mut().zip(prs.par_iter_mut()).zip(seen.par_iter_mut()).enumerate().for_each(
                |(i, ((pi, q), s))| {
                    eos(i, pi, q);
                    *s = vel[i];
                },
            );
        }

        // Wall dummy particles read only fluid neighbours: compute into scratch (one entry per
        // wall or mother, not per particle), then apply.
        let walls = &mut self.wall_slots;
        walls.clear();
        walls.extend((0..n).filter(|&i| alive[i] && status[i].is_wall_like()).map(|i| i as u32));
        let values = &mut self.wall_values;
        values.resize(walls.len(), (0.0, 0.0, Vector::zeros()));
        let (one_material, periodic) = (materials.len() == 1, pb.any());
        let wall_pressures = &self.wall_pressures;
        {
            let (pr, rho, acc) = (&*f.p, &*f.rho, &*f.acc);
            let fp = FluidPass { kernel, support, pb, nl, mat, pos, vel, rho, mass, h, status, material };
            values.par_iter_mut().zip(walls.par_iter()).for_each(|(out, &i)| {
                let i = i as usize;
                // A moving wall's acceleration (what its boundary prescribes; zero at rest)
                // enters as the inertial force of its frame, `g − a_w` (Adami et al. 2012).
                let g_w = if status[i] == LifeStatus::Wall { g - acc[i] } else { g };
                let sums = specialised!(periodic, one_material, fp.wall_sums(i, any_solid, pr, g_w));
                let prescribed = wall_pressures.binary_search_by_key(&i, |&(k, _)| k).ok().map(|k| wall_pressures[k].1);
                *out = match prescribed.or(sums.pressure()) {
                    Some(pw) => {
                        // Walls mirror the fluid velocity for no-slip; mothers continue the
                        // inflow and show the fluid their prescribed velocity as it is.
                        let v = if status[i] == LifeStatus::Wall { sums.dummy_velocity(vel[i]) } else { vel[i] };
                        (pw, materials[material[i]].density(pw), v)
                    }
                    None => (0.0, mat[material[i]].rho0, vel[i]),
                };
            });
        }
        if in_place {
            for (&i, (pw, rw, vw)) in walls.iter().zip(values.iter_mut()) {
                let i = i as usize;
                (f.p[i], f.rho[i], prs[i]) = (*pw, *rw, *pw / (*rw * *rw));
                std::mem::swap(&mut f.vel[i], vw);
            }
            let (pr, rho, vel, prs) = (&*f.p, &*f.rho, &*f.vel, &*prs);
            let walls_only = |i: usize| status[i] == LifeStatus::Wall;
            let ranges = repulsion_ranges::<D>(&mut self.repulsion_range, lj, mass, rho, walls_only);
            let fp = FluidPass { kernel, support, pb, nl, mat, pos, vel, rho, mass, h, status, material };
            let terms = FluidTerms { g, repulsion: lj, ranges, av, morris, mu: &[], per_pair, open_pressure, user };
            fp.accelerations(f.acc, one_material, alive, fixed, &terms, vel, prs, pr);
            for (&i, (_, _, own)) in walls.iter().zip(values.iter()) {
                f.vel[i as usize] = *own;
            }
            return;
        }
        for (&i, &(pw, rw, vw)) in walls.iter().zip(values.iter()) {
            let i = i as usize;
            (f.p[i], f.rho[i], seen[i], prs[i]) = (pw, rw, vw, pw / (rw * rw));
        }
        let (pr, rho) = (&*f.p, &*f.rho);
        let (seen, prs) = (&*seen, &*prs);

        // Each particle's viscosity of the step where a material's depends on the flow: from
        // the velocity gradient beside the walls' no-slip dummies. Walls and mothers have
        // none of their own: their pairs take the fluid particle's (`morris_viscosity`).
        let mu = &mut self.mu;
        if var_mu {
            mu.resize(n, 0.0);
            let state = &*f.stress;
            mu.par_iter_mut().enumerate().for_each(|(i, m)| {
                let mi = &mat[material[i]];
                *m = mi.mu;
                if !mi.variable_mu || !alive[i] || status[i].is_marker() || status[i].is_wall_like() {
                    return;
                }
                let l = velocity_gradient(i, kernel, nl, &pb, pos, vel, seen, rho, mass, h, status, 0.0, false, None);
                let s = if state.is_empty() { Tensor::zeros() } else { state[i] };
                *m = materials[material[i]].pairwise_viscosity(&LocalFlow::new(l, rho[i], s));
            });
        } else {
            mu.clear();
        }
        let mu = &*mu;
        let repels = |i: usize| status[i] == LifeStatus::Wall || mat[material[i]].solid;
        let ranges = repulsion_ranges::<D>(&mut self.repulsion_range, lj, mass, rho, repels);

        // The velocity a solid shows the fluid (`fluid_solid`).
        let solid_seen = &mut self.solid_seen;
        if any_solid {
            solid_seen.resize(n, Vector::zeros());
            solid_seen.par_iter_mut().enumerate().for_each(|(i, vs)| {
                *vs = vel[i];
                if !alive[i] || !mat[material[i]].solid || status[i].is_marker() {
                    return;
                }
                let (mut sw, mut sv) = (0.0, Vector::<D>::zeros());
                for j in nl.of(i) {
                    let j = j as usize;
                    if !status[j].is_fluid_like() || mat[material[j]].solid {
                        continue;
                    }
                    let w = kernel.w(pb.min_image(pos[i] - pos[j]).norm(), 0.5 * (h[i] + h[j]));
                    sw += w;
                    sv += vel[j] * w;
                }
                *vs = fluid_solid::mirrored_velocity(vel[i], sv, sw);
            });
        } else {
            solid_seen.clear();
        }
        let solid_seen = &*solid_seen;

        // Extra stress S of σ = −pI + S where a material has one.
        let tau = &mut self.tau;
        if any_tau {
            tau.resize(n, Tensor::zeros());
            let state = &*f.stress;
            tau.par_iter_mut().enumerate().for_each(|(i, t)| {
                *t = Tensor::zeros();
                if !alive[i] || status[i].is_marker() {
                    return;
                }
                if status[i] == LifeStatus::Dying {
                    // Frozen: keep the stress it had when it started dying.
                    *t = state[i];
                    return;
                }
                if !mat[material[i]].needs_grad {
                    return;
                }
                let solid = mat[material[i]].solid.then_some(SolidOnly { mat, material });
                let l =
                    velocity_gradient(i, kernel, nl, &pb, pos, vel, seen, rho, mass, h, status, 0.0, correct, solid);
                *t = materials[material[i]].extra_stress(&l, &state[i]);
            });
        } else {
            tau.clear();
        }
        if any_grad {
            // Stateless materials keep their latest extra stress in the state slot, for output
            // and so that it can be frozen when a particle starts dying.
            f.stress.par_iter_mut().enumerate().for_each(|(i, s)| {
                let m = &mat[material[i]];
                if alive[i] && status[i] != LifeStatus::Dying && !m.state && m.needs_grad {
                    *s = tau[i];
                }
            });
        }

        // Artificial stress from the tensile principal stresses of solids.
        let art = &mut self.art_stress;
        if let Some(a_s) = a_s {
            art.resize(n, Tensor::zeros());
            art.par_iter_mut().enumerate().for_each(|(i, r)| {
                *r = Tensor::zeros();
                if alive[i] && mat[material[i]].solid && !status[i].is_marker() {
                    *r = a_s.of_stress(&(tau[i] - Tensor::<D>::identity() * pr[i]), rho[i]);
                }
            });
        } else {
            art.clear();
        }
        let art = &*art;

        // The extra stress over ρ², as the momentum sum takes it.
        tau.par_iter_mut().enumerate().for_each(|(i, t)| *t /= rho[i] * rho[i]);
        let tau = &*tau;

        // Corrected kernel gradients for solids (`pressure::corrected`).
        let bmat = &mut self.bmat;
        if correct && any_solid {
            bmat.resize(n, Tensor::identity());
            bmat.par_iter_mut().enumerate().for_each(|(i, b)| {
                *b = if alive[i] && mat[material[i]].solid && !status[i].is_marker() {
                    correction_matrix(i, kernel, nl, &pb, pos, rho, mass, h, status, SolidOnly { mat, material })
                } else {
                    Tensor::identity()
                };
            });
        } else {
            bmat.clear();
        }
        let bmat = &*bmat;

        let defgrad = &mut self.defgrad;
        if hg.is_some() {
            defgrad.resize(n, Tensor::identity());
            defgrad.par_iter_mut().enumerate().for_each(|(i, fi)| {
                *fi = if alive[i] && mat[material[i]].solid && !status[i].is_marker() {
                    let solid = SolidOnly { mat, material };
                    hourglass::reference_deformation_gradient(i, kernel, nl, &pb, pos, x0, mass, h, status, solid)
                } else {
                    Tensor::identity()
                };
            });
        } else {
            defgrad.clear();
        }
        let defgrad = &*defgrad;

        // Momentum: the sum of the pair terms, plus the body force.
        if !any_tau {
            let fp = FluidPass { kernel, support, pb, nl, mat, pos, vel, rho, mass, h, status, material };
            let terms = FluidTerms { g, repulsion: lj, ranges, av, morris, mu, per_pair, open_pressure, user };
            fp.accelerations(f.acc, one_material, alive, fixed, &terms, seen, prs, pr);
            return;
        }
        f.acc.par_iter_mut().enumerate().for_each(|(i, acc)| {
            if status[i] == LifeStatus::Wall {
                return;
            }
            *acc = Vector::zeros();
            if !alive[i] || !status[i].is_integrated() || fixed[i] {
                return;
            }
            let mi = &mat[material[i]];
            let (ri, vi, prs_i, solid_i) = (rho[i], seen[i], prs[i], mi.solid);
            let s_i = if any_tau { tau[i] } else { Tensor::zeros() };
            // Particle spacing of the artificial stress's f_ij = W(r)/W(Δp).
            let dp_i = if a_s.is_some() { (mass[i] / mi.rho0).powf(1.0 / D as f64) } else { 0.0 };
            let mut a = g;
            let open = !solid_i && open_pressure.is_some_and(|zones| zones.adult_beside(nl, status, i));
            for j in nl.of(i) {
                let j = j as usize;
                if status[j].is_marker() {
                    continue;
                }
                let Some(pg) = PairGeometry::new(kernel, support, pb.min_image(pos[i] - pos[j]), h[i], h[j]) else {
                    continue;
                };
                let mjm = &mat[material[j]];
                let solid_j = mjm.solid;
                let (mj, rj) = (mass[j], rho[j]);
                if let (Some(hg), true, true) = (hg, solid_i, solid_j) {
                    let r0 = pb.min_image(x0[i] - x0[j]);
                    let pair = hourglass::spring(
                        kernel,
                        support,
                        hg,
                        pg.r,
                        r0,
                        pg.h,
                        [mi, mjm],
                        [mass[i], mj],
                        &defgrad[i],
                        &defgrad[j],
                    );
                    if let Some((c, s, e)) = pair {
                        a += e * (c * s / mass[i]);
                    }
                }
                if let Some(lj) = lj {
                    // Fluid against a wall or a solid, and the solid's reaction to the fluid.
                    let wall_j = status[j] == LifeStatus::Wall || (solid_j && !solid_i);
                    let fluid_j = solid_i && !solid_j && status[j].is_fluid_like();
                    if wall_j || fluid_j {
                        // The wall's spacing and the fluid's sound speed from either side, so
                        // that the pair force is equal and opposite.
                        let w = if fluid_j { i } else { j };
                        let c0 = if fluid_j { mjm.c0 } else { mi.c0 };
                        let r0 = ranges[w];
                        a += WallRepulsion::acceleration(&pg, r0, lj.strength_for(c0));
                    }
                }
                let v_ij = match (solid_i, solid_j) {
                    (false, true) if status[i].is_fluid_like() => vi - solid_seen[j],
                    (true, false) if status[j].is_fluid_like() => solid_seen[i] - seen[j],
                    // Fluid only: `is_fluid_like` is a life status, which a solid adult shares.
                    (false, false) if per_pair && status[j] == LifeStatus::Wall && status[i].is_fluid_like() => {
                        (vi - vel[j]) * 2.0
                    }
                    _ => vi - seen[j],
                };
                if correct && solid_i && solid_j {
                    // Corrected between solid particles only, whose strain rate is made of
                    // solid neighbours alone: the power of the corrected pair force is then
                    // their stress power, while fluid–solid pairs keep the plain symmetric form.
                    let t_i = s_i - Tensor::<D>::identity() * prs_i;
                    let t_j = tau[j] - Tensor::<D>::identity() * prs[j];
                    a += pressure::corrected(&pg, mj, &t_i, &t_j, &bmat[i], &bmat[j]);
                } else if solid_i != solid_j {
                    let p_f = if solid_i { pr[j] } else { pr[i] };
                    a += fluid_solid::traction(&pg, p_f, mass[i] / ri, mj / rj, mass[i]);
                } else {
                    a += if open {
                        open_boundary_pressure::difference(&pg, mj, pr[i], pr[j], ri, rj)
                    } else {
                        pressure::pressure(&pg, mj, prs_i, prs[j])
                    };
                    if any_tau {
                        a += pressure::extra_stress(&pg, mj, &s_i, &tau[j]);
                    }
                }
                if let Some(a_s) = a_s {
                    let rs = art[i] + art[j];
                    if rs != Tensor::<D>::zeros() {
                        let f = kernel.w(pg.d, pg.h) / kernel.w(dp_i, pg.h);
                        a += a_s.acceleration(&pg, &rs, mj, f);
                    }
                }
                if let Some(morris) = morris {
                    let mu_sum = if mu.is_empty() {
                        morris_viscosity::pair_viscosity(mi.mu, mjm.mu, solid_i, solid_j)
                    } else {
                        let mu_j = if status[j].is_wall_like() { mu[i] } else { mu[j] };
                        if solid_i || solid_j {
                            morris_viscosity::pair_viscosity(mu[i], mu_j, solid_i, solid_j)
                        } else {
                            morris_viscosity::variable_pair_viscosity(mu[i], mu_j)
                        }
                    };
                    if mu_sum > 0.0 {
                        a += morris.acceleration(&pg, mj, mu_sum, ri, rj, v_ij);
                    }
                }
                if let Some(av) = av {
                    a += av.acceleration(&pg, v_ij, 0.5 * (mi.c0 + mjm.c0), ri, rj, mj);
                }
                if !user.is_empty() {
                    let ctx = PairContext { i, j, geometry: &pg, vel: seen, rho, p: pr, mass, status, material };
                    for t in user {
                        a += t.acceleration(&ctx);
                    }
                }
            }
            *acc = a;
        });
    }
}

/// What the pair loops of a simulation without solids read. Without solids every pair is
/// fluid–fluid or fluid–boundary, so the loops below skip the solids' tests; with one material
/// they do not read `material[j]`, and where a neighbour shares the row's `h` the kernel's `1/h̄`
/// and cut-off leave the loop ([`pair_geometry`]). They do the same arithmetic in the same order
/// as the general loops: the results are bitwise equal.
struct FluidPass<'a, const D: usize, K> {
    kernel: &'a K,
    support: f64,
    pb: PeriodicBox<D>,
    nl: &'a NeighbourList,
    mat: &'a [MatInfo],
    pos: &'a [Vector<D>],
    vel: &'a [Vector<D>],
    rho: &'a [f64],
    mass: &'a [f64],
    h: &'a [f64],
    status: &'a [LifeStatus],
    material: &'a [usize],
}

/// [`PairGeometry::new`], with the row's own `h_i` where the neighbour shares it: `h̄ = h_i`
/// exactly then, and everything the kernel derives from it (`1/h̄`, the cut-off) is the same
/// for the whole row and leaves the loop; rows of mixed `h` (mothers, killers) pay per pair.
#[inline(always)]
fn pair_geometry<const D: usize, K: Kernel<D>>(
    kernel: &K,
    support: f64,
    r: Vector<D>,
    hi: f64,
    hj: f64,
) -> Option<PairGeometry<D>> {
    if hj == hi {
        PairGeometry::new(kernel, support, r, hi, hi)
    } else {
        PairGeometry::new(kernel, support, r, hi, hj)
    }
}

impl<const D: usize, K: Kernel<D>> FluidPass<'_, D, K> {
    /// `dρ_i/dt` of a fluid particle: continuity and δ-SPH at the midpoint configuration.
    #[inline(always)]
    fn density_rate<const PERIODIC: bool, const ONE_MATERIAL: bool>(
        &self,
        i: usize,
        offset: f64,
        delta: Option<f64>,
        mirrored: bool,
    ) -> f64 {
        cut!(self, n; pos, vel, rho, mass, h, status, material);
        let (xi, vi, ri, mi) = (pos[i], vel[i], rho[i], material[i]);
        let hi = h[i];
        let c0 = self.mat[mi].c0;
        let mut drho = 0.0;
        for j in self.nl.of(i) {
            let j = j as usize;
            let sj = status[j];
            if sj.is_marker() {
                continue;
            }
            let mut r = xi - pos[j] + (vi - vel[j]) * offset;
            if PERIODIC {
                r = self.pb.min_image(r);
            }
            let Some(g) = pair_geometry(self.kernel, self.support, r, hi, h[j]) else {
                continue;
            };
            let same = ONE_MATERIAL || material[j] == mi;
            let v_ij = if mirrored && sj == LifeStatus::Wall { (vi - vel[j]) * 2.0 } else { vi - vel[j] };
            let (mj, rj) = (mass[j], rho[j]);
            drho += continuity::rate(&g, continuity::weight(same, ri, mj, rj), v_ij);
            if let Some(delta) = delta {
                if same && sj.is_fluid_like() {
                    drho += delta_sph::rate(&g, delta, c0, ri, rj, mj);
                }
            }
        }
        drho
    }

    /// `dv_i/dt` of a fluid particle beside fluids and fixed boundaries: the pair terms of
    /// [`Simulation::forces`] that apply without solids, in the same order, plus `g`.
    #[inline(always)]
    fn acceleration<const PERIODIC: bool, const ONE_MATERIAL: bool>(
        &self,
        i: usize,
        terms: &FluidTerms<'_, D>,
        seen: &[Vector<D>],
        prs: &[f64],
        pr: &[f64],
    ) -> Vector<D> {
        cut!(self, n; pos, vel, rho, mass, h, status, material);
        let (seen, prs) = (&seen[..n], &prs[..n]);
        let mi = &self.mat[material[i]];
        let (ri, vi, prs_i) = (rho[i], seen[i], prs[i]);
        let hi = h[i];
        let fluid_i = status[i].is_fluid_like();
        let mut a = terms.g;
        // Beside an open boundary, the difference form (`open_boundary_pressure`).
        let open = terms.open_pressure.is_some_and(|zones| zones.adult_beside(self.nl, status, i));
        for j in self.nl.of(i) {
            let j = j as usize;
            let sj = status[j];
            if sj.is_marker() {
                continue;
            }
            let mut r = pos[i] - pos[j];
            if PERIODIC {
                r = self.pb.min_image(r);
            }
            let Some(pg) = pair_geometry(self.kernel, self.support, r, hi, h[j]) else {
                continue;
            };
            let mjm = if ONE_MATERIAL { mi } else { &self.mat[material[j]] };
            let (mj, rj) = (mass[j], rho[j]);
            if let Some(lj) = terms.repulsion {
                if sj == LifeStatus::Wall {
                    a += WallRepulsion::acceleration(&pg, terms.ranges[j], lj.strength_for(mi.c0));
                }
            }
            let v_ij =
                if terms.per_pair && sj == LifeStatus::Wall && fluid_i { (vi - vel[j]) * 2.0 } else { vi - seen[j] };
            if open {
                a += open_boundary_pressure::difference(&pg, mj, pr[i], pr[j], ri, rj);
            } else {
                a += pressure::pressure(&pg, mj, prs_i, prs[j]);
            }
            if let Some(morris) = terms.morris {
                let mu_sum = if terms.mu.is_empty() {
                    morris_viscosity::pair_viscosity(mi.mu, mjm.mu, false, false)
                } else {
                    // A wall has no viscosity of its own: the pair shears at the fluid's.
                    let mu_j = if sj.is_wall_like() { terms.mu[i] } else { terms.mu[j] };
                    morris_viscosity::variable_pair_viscosity(terms.mu[i], mu_j)
                };
                if mu_sum > 0.0 {
                    a += morris.acceleration(&pg, mj, mu_sum, ri, rj, v_ij);
                }
            }
            if let Some(av) = terms.av {
                a += av.acceleration(&pg, v_ij, 0.5 * (mi.c0 + mjm.c0), ri, rj, mj);
            }
            if !terms.user.is_empty() {
                let ctx = PairContext {
                    i,
                    j,
                    geometry: &pg,
                    vel: seen,
                    rho: self.rho,
                    p: pr,
                    mass: self.mass,
                    status: self.status,
                    material: self.material,
                };
                for t in terms.user {
                    a += t.acceleration(&ctx);
                }
            }
        }
        a
    }

    /// Every particle's acceleration: [`acceleration`](Self::acceleration) for the live,
    /// integrated, free ones, zero for the others but walls, which keep what their boundary
    /// prescribed.
    #[allow(clippy::too_many_arguments)]
    fn accelerations(
        &self,
        acc: &mut [Vector<D>],
        one_material: bool,
        alive: &[bool],
        fixed: &[bool],
        terms: &FluidTerms<'_, D>,
        seen: &[Vector<D>],
        prs: &[f64],
        pr: &[f64],
    ) {
        let periodic = self.pb.any();
        acc.par_iter_mut().enumerate().for_each(|(i, a)| {
            // A wall's acceleration is its boundary's prescription (the wall sums read it).
            if self.status[i] == LifeStatus::Wall {
                return;
            }
            *a = if alive[i] && self.status[i].is_integrated() && !fixed[i] {
                specialised!(periodic, one_material, self.acceleration(i, terms, seen, prs, pr))
            } else {
                Vector::zeros()
            };
        });
    }

    /// The kernel-weighted fluid sums of wall or mother `i` (Adami et al. 2012).
    #[inline(always)]
    fn wall_sums<const PERIODIC: bool, const ONE_MATERIAL: bool>(
        &self,
        i: usize,
        solids: bool,
        pr: &[f64],
        g: Vector<D>,
    ) -> FluidSums<D> {
        cut!(self, n; pos, vel, rho, h, status, material);
        let mut sums = FluidSums::new();
        for j in self.nl.of(i) {
            let j = j as usize;
            // Fluid only: a solid beside the wall (an elastic wall ending on a rigid one)
            // carries its own stress, not the fluid pressure the wall mirrors.
            if !status[j].is_fluid_like() || (solids && self.mat[material[j]].solid) {
                continue;
            }
            let mut r = pos[i] - pos[j];
            if PERIODIC {
                r = self.pb.min_image(r);
            }
            // As `pair_geometry`: the row's own `h` where the neighbour shares it.
            let h = if h[j] == h[i] { h[i] } else { 0.5 * (h[i] + h[j]) };
            let w = self.kernel.w(r.norm(), h);
            sums.add(w, pr[j], rho[j], vel[j], r, g);
        }
        sums
    }
}

/// The momentum terms of a pass without solids, and their settings.
struct FluidTerms<'a, const D: usize> {
    g: Vector<D>,
    repulsion: Option<WallRepulsion>,
    /// Each particle's repulsion range (empty without repulsion).
    ranges: &'a [f64],
    av: Option<ArtificialViscosity>,
    morris: Option<MorrisViscosity>,
    /// Each particle's viscosity where a material's varies (empty otherwise).
    mu: &'a [f64],
    per_pair: bool,
    /// The difference form of the pressure gradient beside outlets.
    open_pressure: Option<OpenZones>,
    user: &'a [Box<dyn PairForce<D>>],
}

/// The wall repulsion range `r0` of each particle that repels (none without repulsion): walls,
/// and solids, which repel the fluid as walls do; 0 for the others, which the pair loops never
/// read (a root each for the fluid would cost what it did per pair).
fn repulsion_ranges<'a, const D: usize>(
    out: &'a mut Vec<f64>,
    lj: Option<WallRepulsion>,
    mass: &[f64],
    rho: &[f64],
    repels: impl Fn(usize) -> bool + Sync,
) -> &'a [f64] {
    out.clear();
    if let Some(lj) = lj {
        out.resize(mass.len(), 0.0);
        out.par_iter_mut().enumerate().for_each(|(i, r0)| {
            if repels(i) {
                *r0 = lj.range::<D>(mass[i], rho[i]);
            }
        });
    }
    out
}
