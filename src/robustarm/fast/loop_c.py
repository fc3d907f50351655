"""The sampled-data closed loop as one C translation unit around the controller's library.

The unit includes ``<prefix>_controller.c`` — the file ``robustarm export`` writes for the same
design, byte for byte but for the provenance comment — and adds the plant's forward dynamics
(:mod:`robustarm.codegen.plant_c`) and the loop of :func:`robustarm.simulate.simulate`:

- at t_k = k·T_s the controller's ``*_step`` reads q, q̇ and the reference, gives τ_k;
- the running metrics see the sample (``metrics.accumulate_sample``), the log keeps it every
  ``log_every`` samples (q, q̇, τ and the law's ``*_log``);
- a non-finite τ ends the run (``options.torque_status``); otherwise τ is held over
  [t_k, t_{k+1}) and the plant integrated by RK4 with ``substeps`` steps
  (``integrators.rk4_stage`` / ``rk4_combine``), then ``options.state_status`` applies.

One exported function runs ``b0 … b1 − 1`` of a batch (``robustarm_runs``), so threads can
share a batch; each run reads its row of plant_p and of the initial states and writes only its
own rows: a run's numbers do not depend on the batch or the thread that ran it.

The loop's own arithmetic (RK4, the metrics, the status rules) is written here in C beside the
Python kernels it mirrors (named above); the tests hold the two to the golden record.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from robustarm.metrics import (
    ACC_EFFORT,
    ACC_FINAL,
    ACC_LAST_OUT,
    ACC_LATE_COUNT,
    ACC_LATE_MAX,
    ACC_LATE_SUM_SQ,
    ACC_MAX,
    ACC_MAX_TAU,
    ACC_SATURATED,
    ACC_SUM_SQ,
    ACC_TV,
    RUNNING_ROWS,
)
from robustarm.options import BOUND_EXCEEDED, OK, STATE_NOT_FINITE, TORQUE_NOT_FINITE

if TYPE_CHECKING:  # the generator imports sympy: not for loading a built loop
    from robustarm.codegen.source import Library

ENTRY = "robustarm_runs"
SET_LAW = "robustarm_set_law"  # the law's numbers in (Library.constants' order, flattened)

LOOP = """
/* == the closed loop (robustarm.fast.loop_c) ============================================== */

#define ACC(r, i) acc[(r) * N + (i)]

static void accumulate_sample(double *acc, long k, double t, double t_prev, int late,
    const double *q_d, const double *q, const double *tau, double *tau_prev, double tolerance)
{
    /* metrics.accumulate_sample */
    int i, outside = 0;
    for (i = 0; i < N; ++i) {
        const double err = q_d[i] - q[i];
        const double a = fabs(err);
        ACC(@SUM_SQ@, i) += err * err;
        ACC(@MAX@, i) = fmax(ACC(@MAX@, i), a);
        if (late) {
            ACC(@LATE_SUM_SQ@, i) += err * err;
            ACC(@LATE_MAX@, i) = fmax(ACC(@LATE_MAX@, i), a);
        }
        ACC(@FINAL@, i) = a;
        ACC(@MAX_TAU@, i) = fmax(ACC(@MAX_TAU@, i), fabs(tau[i]));
        if (k > 0) {
            ACC(@TV@, i) += fabs(tau[i] - tau_prev[i]);
            ACC(@EFFORT@, 0) += tau_prev[i] * tau_prev[i] * (t - t_prev);
        }
        tau_prev[i] = tau[i];
        outside = outside || a > tolerance;
    }
    if (late) ACC(@LATE_COUNT@, 0) += 1.0;
    if (outside) ACC(@LAST_OUT@, 0) = (double)k;
    else if (k == 0) ACC(@LAST_OUT@, 0) = -1.0;
}

static int torque_status(const double *tau)
{
    /* options.torque_status */
    int i;
    for (i = 0; i < N; ++i)
        if (!isfinite(tau[i])) return @TORQUE_NOT_FINITE@;
    return @OK@;
}

static int state_status(const double *x, double bound)
{
    /* options.state_status */
    double largest = 0.0;
    int i;
    for (i = 0; i < 2 * N; ++i) {
        if (!isfinite(x[i])) return @STATE_NOT_FINITE@;
        largest = fmax(largest, fabs(x[i]));
    }
    return largest > bound ? @BOUND_EXCEEDED@ : @OK@;
}

/* -- the real-arm conditions (robustarm.hardware; off unless defined above) ------------ */

typedef struct loop_context {
    const double *plant_p;  /* this run's varying plant parameters */
    int segment;            /* 1 once the payload change is in force (from t_k >= its time) */
    double t;               /* the sample's time, for the oracle's disturbance */
    const double *previous; /* τ_{k−1}: what the drives applied over the last period */
    const double *delayed;  /* with the delay: the torque already decided for this period */
    double dt;              /* T_s [s] */
    const double *x;        /* the true state [q; q̇] at the sample (the law reads the sensors') */
    const void *mj_model;   /* with MuJoCo as the plant: this run's mjModel and mjData */
    void *mj_data;
#ifdef SAMPLE_SHARED
    int prepared;           /* shared holds plant_prepare's values of this sample's true state */
    double shared[SAMPLE_SHARED];
#endif
} loop_context;

static void disturbance(double t, double *tau)
{
    /* tau += τ_d(t), in the order of hardware.disturbance.Disturbance.__call__ */
#if defined(DIST_CONSTANT) || defined(DIST_AMPLITUDE) || defined(DIST_STEP)
    int i;
    for (i = 0; i < N; ++i) {
        double d = 0.0;
#ifdef DIST_CONSTANT
        d = d + DIST_CONSTANT[i];
#endif
#ifdef DIST_AMPLITUDE
        d = d + DIST_AMPLITUDE[i] * sin(DIST_OMEGA[i] * t + DIST_PHASE[i]);
#endif
#ifdef DIST_STEP
        if (t >= DIST_STEP_TIME) d = d + DIST_STEP[i];
#endif
        tau[i] = tau[i] + d;
    }
#else
    (void)t;
    (void)tau;
#endif
}

static void limit(const double *command, const double *previous, double dt, double *tau)
{
    /* hardware.actuators.Actuators.apply: the rate limit, then the torque limit (NaN passes) */
    int i;
    for (i = 0; i < N; ++i) {
        double u = command[i];
#ifdef RATE_LIMIT
        {
            const double step = RATE_LIMIT[i] * dt;
            const double lo = previous[i] - step, hi = previous[i] + step;
            u = u < lo ? lo : (u > hi ? hi : u);
        }
#endif
#ifdef TORQUE_LIMIT
        u = u < -TORQUE_LIMIT[i] ? -TORQUE_LIMIT[i] : (u > TORQUE_LIMIT[i] ? TORQUE_LIMIT[i] : u);
#endif
        tau[i] = u;
    }
    (void)previous;
    (void)dt;
}

#ifdef MUJOCO_PLANT
static void mujoco_advance(const loop_context *c, double *x, const double *tau, double t,
    double h, long substeps)
{
    /* models.tree.mujoco_engine.MujocoEngine.advance: the state in, `substeps` mj_step of h
       (MuJoCo's RK4) with τ held and the disturbance taken at the start of each step, out */
    const mjModel *m = (const mjModel *)c->mj_model;
    mjData *d = (mjData *)c->mj_data;
    long j;
    int i;
    for (i = 0; i < N; ++i) {
        d->qpos[i] = x[i];
        d->qvel[i] = x[N + i];
    }
    for (j = 0; j < substeps; ++j) {
#if defined(DIST_CONSTANT) || defined(DIST_AMPLITUDE) || defined(DIST_STEP)
        double extra[N];
        for (i = 0; i < N; ++i) extra[i] = 0.0;
        disturbance(t + (double)j * h, extra);
        for (i = 0; i < N; ++i) d->qfrc_applied[i] = tau[i] + extra[i];
#else
        for (i = 0; i < N; ++i) d->qfrc_applied[i] = tau[i];
#endif
        mj_step(m, d);
    }
    for (i = 0; i < N; ++i) {
        x[i] = d->qpos[i];
        x[N + i] = d->qvel[i];
    }
}
#else
static void acceleration(loop_context *c, double t, const double *q, const double *dq,
    const double *tau, double *ddq, int at_sample)
{
    /* plant.Plant.acceleration: the model in force, the disturbance at t added to τ */
    double applied[N];
    int i;
    for (i = 0; i < N; ++i) applied[i] = tau[i];
    disturbance(t, applied);
#ifdef SAMPLE_SHARED
    if (at_sample) {
        /* At the sample's true state the loop needs q̈ twice (V̇'s, for the law's candidate
           torque, and RK4's first stage): what q̈ needs of the state alone once (B and n, or
           the ABA's kinematics and articulated inertias), then the rest per torque, as
           plant_forward computes it, to the bit */
#ifdef PAYLOAD_CHANGE_TIME
        if (c->segment) {
            if (!c->prepared) after_prepare(c->plant_p, q, dq, c->shared);
            c->prepared = 1;
            after_finish(c->plant_p, q, dq, c->shared, applied, ddq);
            return;
        }
#endif
        if (!c->prepared) plant_prepare(c->plant_p, q, dq, c->shared);
        c->prepared = 1;
        plant_finish(c->plant_p, q, dq, c->shared, applied, ddq);
        return;
    }
#else
    (void)at_sample;
#endif
#ifdef PAYLOAD_CHANGE_TIME
    if (c->segment) {
        after_forward(c->plant_p, q, dq, applied, ddq);
        return;
    }
#endif
    plant_forward(c->plant_p, q, dq, applied, ddq);
}

@PLANT_ACCELERATION@
static void derivative(loop_context *c, double t, const double *x, const double *tau,
    double *out, int at_sample)
{
    /* ẋ = [q̇; q̈] under the held τ; at_sample: x is the sample's true state */
    int i;
    for (i = 0; i < N; ++i) out[i] = x[N + i];
    acceleration(c, t, x, x + N, tau, out + N, at_sample);
}
#endif

static void measure(long k, double dt, const double *noise, const double *x, double *q_m,
    double *dq_m, double *q_previous)
{
    /* hardware.sensors.Sensors.measure: noise (this sample's row of the run's table: the
       position noise, then the velocity noise), quantization, the velocity */
    int i;
    for (i = 0; i < N; ++i) {
        double v = x[i];
#ifdef NOISE_Q
        v = v + NOISE_Q[i] * noise[i];
#endif
#ifdef RESOLUTION
        v = RESOLUTION[i] * nearbyint(v / RESOLUTION[i]);  /* half to even, as np.round */
#endif
        q_m[i] = v;
    }
#ifdef VELOCITY_DIFFERENCE
    for (i = 0; i < N; ++i) {
        dq_m[i] = (q_m[i] - (k == 0 ? q_m[i] : q_previous[i])) / dt;
        q_previous[i] = q_m[i];
    }
    (void)x;
#else
    for (i = 0; i < N; ++i) {
        dq_m[i] = x[N + i];
#ifdef NOISE_DQ
        dq_m[i] = dq_m[i] + NOISE_DQ[i] * noise[NOISE_DQ_OFFSET + i];
#endif
    }
    (void)q_previous;
#endif
    (void)k;
    (void)dt;
    (void)noise;
}

static long run_one(const double *plant_p, double *x, const double *refs, long steps, double dt,
    long substeps, double bound, long log_every, long rows, double late_start,
    double tolerance, double *series, double *signals, double *acc, int with_metrics,
    double *rho_final, const double *noise, const void *mj_model, void *mj_data)
{
    @PREFIX@_state s;
    loop_context c;
    double tau[N], command[N], tau_prev[N], previous[N], pending[N], delayed[N], arriving[N];
    double disturbance_now[N];
    double q_m[N], dq_m[N], q_previous[N], xs[2 * N], ks[4][2 * N], logged[@LOG_SIZE@ + 1];
    const double h = dt / (double)substeps;
    long k;
    int i, status = @OK@;
    for (i = 0; i < N; ++i) tau_prev[i] = previous[i] = pending[i] = delayed[i] = 0.0;
    c.plant_p = plant_p;
    c.segment = 0;
    c.t = 0.0;
    c.previous = previous;
    c.delayed = delayed;
    c.dt = dt;
    c.x = x;
    c.mj_model = mj_model;
    c.mj_data = mj_data;
#ifdef SAMPLE_SHARED
    c.prepared = 0;
#endif
    /* the controller starts from what it reads, as a real one would (simulate.py) */
    measure(0, dt, noise, x, q_m, dq_m, q_previous);
    @PREFIX@_init(&s, q_m, dq_m);
    @SET_PLANT@
    *rho_final = 0.0;
    for (k = 0; k <= steps; ++k) {
        const double t = (double)k * dt;
        const double *q_d = refs + k * N;
        const double *dq_d = refs + (steps + 1) * N + k * N;
        const double *ddq_d = refs + 2 * (steps + 1) * N + k * N;
        long sub;
        int stage;
        c.t = t;
#ifdef SAMPLE_SHARED
        c.prepared = 0;
#endif
#ifdef PAYLOAD_CHANGE_TIME
        c.segment = t >= PAYLOAD_CHANGE_TIME;
#endif
        if (k > 0) measure(k, dt, noise + k * NOISE_ROW, x, q_m, dq_m, q_previous);
#ifdef DELAY
        limit(pending, previous, dt, delayed);  /* last sample's command reaches the drives */
#endif
        @PREFIX@_step(&s, t, q_m, dq_m, q_d, dq_d, ddq_d, command);
        @PREFIX@_log(&s, logged);
        @RHO@
#ifdef DELAY
        for (i = 0; i < N; ++i) {
            arriving[i] = pending[i];
            tau[i] = delayed[i];
            pending[i] = command[i];
        }
#else
        for (i = 0; i < N; ++i) arriving[i] = command[i];
        limit(command, previous, dt, tau);
#endif
        for (i = 0; i < N; ++i) disturbance_now[i] = 0.0;
        disturbance(t, disturbance_now);
        if (with_metrics)  /* Result.metrics' saturated_fraction, counted as the run goes */
            for (i = 0; i < N; ++i) ACC(@SATURATED@, i) += (double)(tau[i] != arriving[i]);
        if (with_metrics)
            accumulate_sample(acc, k, t, (double)(k - 1) * dt, t >= late_start, q_d, x, tau,
                              tau_prev, tolerance);
        if (k % log_every == 0 && k / log_every < rows) {
            const long r = k / log_every;
            int j;
            for (i = 0; i < N; ++i) {
                series[(0 * rows + r) * N + i] = x[i];
                series[(1 * rows + r) * N + i] = x[N + i];
                series[(2 * rows + r) * N + i] = tau[i];
            }
            for (j = 0; j < @LOG_SIZE@; ++j) signals[j * rows + r] = logged[j];
            @EXTRA_LOG@
        }
        status = torque_status(command);
        if (status != @OK@) return status * (steps + 1) + k;
        if (k == steps) break;
        for (i = 0; i < N; ++i) previous[i] = tau[i];
        /* τ held over [t_k, t_k+1) (ZOH); RK4 with `substeps` steps (integrators.rk4_step_timed) */
#ifdef MUJOCO_PLANT
        mujoco_advance(&c, x, tau, t, h, substeps);
        (void)sub;
        (void)stage;
        (void)ks;
        (void)xs;
#else
        for (sub = 0; sub < substeps; ++sub) {
            const double t0 = t + (double)sub * h;
            for (stage = 0; stage < 4; ++stage) {
                double ts = t0;
                if (stage == 0) {
                    for (i = 0; i < 2 * N; ++i) xs[i] = x[i];
                } else {
                    const double cs = stage == 3 ? h : 0.5 * h;
                    ts = t0 + cs;
                    for (i = 0; i < 2 * N; ++i) xs[i] = x[i] + cs * ks[stage - 1][i];
                }
                derivative(&c, ts, xs, tau, ks[stage], sub == 0 && stage == 0);
            }
            for (i = 0; i < 2 * N; ++i)
                x[i] = x[i] + (h / 6.0) * (ks[0][i] + 2 * ks[1][i] + 2 * ks[2][i] + ks[3][i]);
        }
#endif
        status = state_status(x, bound);
        if (status != @OK@) return status * (steps + 1) + k;
    }
    (void)q_previous;
    (void)arriving;
    return steps;
}

/* Runs b0 … b1 − 1 of a batch. Per run b: plant_p + b·n_params its varying plant parameters,
   x + b·2N its initial state (overwritten with the last), series + b·3·rows·N, signals +
   b·SIGNALS·rows, acc + b·RUNNING_ROWS·N, noise + b·(steps + 1)·NOISE_ROW its sensors' noise;
   outcome[b] = status·(steps + 1) + k_last; with MuJoCo as the plant, mj_models[b] and
   mj_datas[b] its mjModel and mjData (NULL otherwise). */
void @ENTRY@(long b0, long b1, long n_params, const double *plant_p, double *x,
    const double *refs, long steps, double dt, long substeps, double bound, long log_every,
    long rows, double late_start, double tolerance, double *series, double *signals,
    double *acc, long *outcome, double *rho_final, int with_metrics, const double *noise,
    const void *const *mj_models, void *const *mj_datas)
{
    long b;
    for (b = b0; b < b1; ++b)
        outcome[b] = run_one(plant_p + b * n_params, x + b * 2 * N, refs, steps, dt, substeps,
                             bound, log_every, rows, late_start, tolerance,
                             series + b * 3 * rows * N, signals + b * SIGNALS * rows,
                             acc + b * @ROWS@ * N, with_metrics, rho_final + b,
                             noise + b * (steps + 1) * NOISE_ROW,
                             mj_models ? mj_models[b] : 0, mj_datas ? mj_datas[b] : 0);
}
"""


# The privileged q̈ the robust law may read (codegen.laws.robust.PLANT_ACCELERATION): the true
# plant's at this sample for a candidate torque, as the drives will apply it over the period
# (simulate._acceleration_oracle: the limits, or with the delay the torque already decided).
PLANT_ACCELERATION = """static void plant_acceleration(const void *plant, const double q[N],
    const double dq[N], const double tau[N], double ddq[N])
{
    loop_context *c = (loop_context *)plant;  /* run_one's own: it keeps the sample's values */
    double applied[N];
    (void)q;  /* what the law read; the true plant's q̈ is at its true state */
    (void)dq;
#ifdef DELAY
    int i;
    for (i = 0; i < N; ++i) applied[i] = c->delayed[i];
    (void)tau;
#else
    limit(tau, c->previous, c->dt, applied);
#endif
    acceleration(c, c->t, c->x, c->x + N, applied, ddq, 1);
}
"""


# With MuJoCo as the plant: its header first (the controller's N macro would rename its fields).
MUJOCO_HEAD = "#define MUJOCO_PLANT\n#include <mujoco/mujoco.h>\n"


def _set_law(lib: Library) -> str:
    """The function that sets the law's numbers of a built loop: one build runs every design
    whose controller differs only in them (a tuning's trials, a campaign's designs)."""
    lines = []
    for constant in lib.constants:
        if constant.array:
            size = len(constant.values)
            lines.append(f"    for (i = 0; i < {size}; ++i) {constant.name}[i] = p[k++];")
        else:
            lines.append(f"    {constant.name} = p[k++];")
    body = "\n".join(lines)
    return (
        f"void {SET_LAW}(const double *p)\n{{\n    long k = 0;\n    int i = 0;\n{body}\n"
        "    (void)i;\n    (void)k;\n    (void)p;\n}"
    )


def loop_source(
    lib: Library,
    plant: str,
    *,
    privileged: bool,
    rho_index: int | None,
    conditions: str = "#define NOISE_ROW 0",
    extra_log: str = "(void)0;",
    signals: int | None = None,
    after: str = "",
    mujoco: bool = False,
    shared: int = 0,
) -> str:
    """The translation unit: the controller's source (included by name, so the file compiled is
    the file written), the plant's ``plant_forward`` text (and ``after_forward``, the plant
    after a payload change), the conditions' constants (:mod:`.conditions`) and the loop;
    ``signals`` the rows logged per sample (the law's and the conditions'); ``mujoco``: MuJoCo
    steps the plant (``plant`` is then empty: the mjModel and mjData are run-time inputs);
    ``shared``: the doubles the plants' ``*_prepare`` store (0: they have none)."""
    log_size = f"{lib.prefix.upper()}_LOG_SIZE"
    values = {
        "SUM_SQ": ACC_SUM_SQ,
        "MAX": ACC_MAX,
        "LATE_SUM_SQ": ACC_LATE_SUM_SQ,
        "LATE_MAX": ACC_LATE_MAX,
        "FINAL": ACC_FINAL,
        "MAX_TAU": ACC_MAX_TAU,
        "TV": ACC_TV,
        "EFFORT": ACC_EFFORT,
        "LATE_COUNT": ACC_LATE_COUNT,
        "LAST_OUT": ACC_LAST_OUT,
        "ROWS": RUNNING_ROWS,
        "SATURATED": ACC_SATURATED,
        "OK": OK,
        "TORQUE_NOT_FINITE": TORQUE_NOT_FINITE,
        "STATE_NOT_FINITE": STATE_NOT_FINITE,
        "BOUND_EXCEEDED": BOUND_EXCEEDED,
        "PREFIX": lib.prefix,
        "LOG_SIZE": f"{lib.prefix.upper()}_LOG_SIZE",
        "ENTRY": ENTRY,
        "SET_PLANT": "s.plant = &c;" if privileged else "(void)0;",
        "PLANT_ACCELERATION": PLANT_ACCELERATION if privileged else "",
        "RHO": "(void)0;" if rho_index is None else f"*rho_final = logged[{rho_index}];",
        "EXTRA_LOG": extra_log,
    }
    text = LOOP
    for key, value in values.items():
        text = text.replace(f"@{key}@", str(value))
    head = (
        "/* robustarm's compiled closed loop: generated, do not edit. */\n"
        + (MUJOCO_HEAD if mujoco else "")
        + f"#define {lib.prefix.upper()}_CONSTANT  /* empty: the law's numbers are set by "
        f"{SET_LAW} */\n"
        f'#include "{lib.source_name}"\n\n{_set_law(lib)}\n\n'
        "/* == the plant (robustarm.codegen.plant_c) ========================================= */\n"
    )
    count = log_size if signals is None else str(signals)
    # a sample's true state prepared once for its two q̈ (plant_c's halves)
    plant = (f"#define SAMPLE_SHARED {shared}\n" if shared else "") + plant
    middle = (
        f"{after}\n\n/* == the conditions (robustarm.fast.conditions) == */\n{conditions}\n"
        f"#define SIGNALS {count}\n"
    )
    return head + plant + "\n" + middle + text


__all__ = ["ENTRY", "SET_LAW", "loop_source"]
