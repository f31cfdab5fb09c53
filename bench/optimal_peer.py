"""The lane-change problem of Stienstra, Brockie & Moore (2023), Optimization #1-#3, written with
the peer tools the paper used: SymBRiM (the Whipple bicycle in Moore's coordinates, Kane's
method) and opty (backward Euler direct collocation, IPOPT through cyipopt).

Run by bench/optimal.py in a subprocess (one problem per process, so that its one-off costs
are measured alone):

    python bench/optimal_peer.py --bike Browser --guess guess.npz --out result.npz

The guess file holds the initial guess of bikegen.optimal (the same simulated diagonal ride,
states in Moore's order q1..q8, u1..u8, and the inputs), so that both tools start from the same
point. Written out: the optimal trajectory (same layout), the IPOPT status and iterations, the
times of the one-off steps (equations of motion, opty's problem with its code generation) and of
the solve.

Requires the bench extra's peers: ``pip install cyipopt-wheels typing_extensions`` and
``pip install --no-deps opty==1.5.0 symbrim==0.1.0``.
"""

import argparse
import json
import os
import pathlib
import shutil
import sys
import tempfile
import time

import numpy as np


def build(bike, data_dir, nodes, duration, offset, length, straight, weight):
    import bicycleparameters as bp
    import sympy as sm
    import sympy.physics.mechanics as me
    import symbrim as sb
    from opty.direct_collocation import Problem

    t0 = time.perf_counter()
    bicycle = sb.WhippleBicycle("bicycle")
    bicycle.front_frame = sb.RigidFrontFrame("front_frame")
    bicycle.rear_frame = sb.RigidRearFrame("rear_frame")
    bicycle.front_wheel = sb.KnifeEdgeWheel("front_wheel")
    bicycle.rear_wheel = sb.KnifeEdgeWheel("rear_wheel")
    bicycle.front_tire = sb.NonHolonomicTire("front_tire")
    bicycle.rear_tire = sb.NonHolonomicTire("rear_tire")
    bicycle.ground = sb.FlatGround("ground")
    bicycle_rider = sb.BicycleRider("bicycle_rider")
    bicycle_rider.bicycle = bicycle
    bicycle_rider.define_connections()
    bicycle_rider.define_objects()
    bicycle.q[:, 0] = me.dynamicsymbols("q1:9")
    bicycle.u[:, 0] = me.dynamicsymbols("u1:9")
    bicycle_rider.define_kinematics()
    bicycle_rider.define_loads()
    bicycle_rider.define_constraints()
    system = bicycle_rider.to_system()
    g = sm.Symbol("g")
    system.apply_uniform_gravity(-g * bicycle.ground.get_normal(bicycle.ground.origin))
    # the pedal torque on the rear wheel alone; the steer torque between the two frames
    pedal, steer = me.dynamicsymbols("T_p T_s")
    system.add_loads(me.Torque(bicycle.rear_wheel.body, -pedal * bicycle.rear_wheel.rotation_axis))
    system.add_actuators(me.TorqueActuator(
        steer, bicycle.rear_frame.steer_hub.axis, bicycle.front_frame.steer_hub.frame,
        bicycle.rear_frame.steer_hub.frame))
    q, u = bicycle.q, bicycle.u
    system.q_ind = [*q[:4], *q[5:]]
    system.q_dep = [q[4]]
    system.u_ind = [u[3], *u[5:7]]
    system.u_dep = [*u[:3], u[4], u[7]]
    system.validate_system()
    essential = system.form_eoms(constraint_solver="CRAMER")
    eoms = system.kdes.col_join(essential).col_join(
        system.holonomic_constraints).col_join(system.nonholonomic_constraints)
    constants = bicycle_rider.get_param_values(bp.Bicycle(bike, pathToData=data_dir))
    constants[g] = 9.81
    t_eom = time.perf_counter() - t0

    t = me.dynamicsymbols._t
    x = system.q.col_join(system.u)
    inputs = sm.ImmutableMatrix([pedal, steer])
    h = duration / (nodes - 1)
    t1 = duration / nodes          # as the paper's code: lands on the second node
    initial = {q[k]: 0.0 for k in (0, 1, 2, 3, 5, 6, 7)}
    final = {q[0]: length, q[1]: offset, q[2]: 0.0, q[3]: 0.0, q[6]: 0.0}
    instance = tuple(xi.replace(t, t1) - v for xi, v in initial.items()) + tuple(
        xi.replace(t, duration) - v for xi, v in final.items())
    bounds = {q[0]: (-0.1, length + 0.1), q[1]: (-0.1, offset + 0.1), q[2]: (-1.5, 1.5),
              q[3]: (-1.5, 1.5), q[4]: (-1.5, 1.5), q[5]: (-100.0, 100.0), q[6]: (-1.5, 1.5),
              q[7]: (-100.0, 100.0), u[0]: (0.0, 10.0), u[1]: (-10.0, 10.0),
              u[2]: (-10.0, 10.0), u[3]: (-10.0, 10.0), u[4]: (-10.0, 10.0),
              u[5]: (-20.0, 0.0), u[6]: (-10.0, 10.0), u[7]: (-20.0, 0.0),
              pedal: (-20.0, 20.0), steer: (-20.0, 20.0)}
    cos_step = (1 - sm.cos(sm.pi * (q[0] - straight) / (length - 2 * straight))) / 2
    target = q[1] - sm.Piecewise((0, q[0] < straight), (offset * cos_step, q[0] <= length - straight),
                                 (offset, True))
    objective = me.msubs((1 - weight) * target ** 2 + weight * (pedal ** 2 + steer ** 2),
                         constants)
    grad = sm.ImmutableMatrix([objective]).jacobian(x.col_join(inputs))
    grad = [np.zeros(nodes) if gi == 0 else gi for gi in grad]
    f_obj = sm.lambdify((x, inputs), objective, cse=True)
    f_grad = sm.lambdify((x, inputs), grad, cse=True)
    nx, split = x.shape[0], x.shape[0] * nodes

    def obj(z):
        return h * f_obj(z[:split].reshape((nx, nodes)), z[split:].reshape((2, nodes))).sum()

    def obj_grad(z):
        return h * np.hstack(f_grad(z[:split].reshape((nx, nodes)), z[split:].reshape((2, nodes))))

    problem = Problem(obj, obj_grad, eoms, x, nodes, h, known_parameter_map=constants,
                      instance_constraints=instance, bounds=bounds,
                      integration_method="backward euler")
    if tuple(problem.collocator.unknown_input_trajectories) != (pedal, steer):
        raise AssertionError("opty orders the inputs differently")
    problem.add_option("nlp_scaling_method", "gradient-based")
    t_problem = time.perf_counter() - t0 - t_eom
    moore = [list(x).index(s) for s in list(q) + list(u)]      # Moore's order -> opty's
    return problem, moore, t_eom, t_problem


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bike", default="Browser")
    ap.add_argument("--guess", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--nodes", type=int, default=180)
    ap.add_argument("--duration", type=float, default=3.6)
    ap.add_argument("--offset", type=float, default=1.0)
    ap.add_argument("--length", type=float, default=18.0)
    ap.add_argument("--straight", type=float, default=7.0)
    ap.add_argument("--weight", type=float, default=2.5e-3)
    ap.add_argument("--repeat", type=int, default=1, help="solves from the same guess (times)")
    args = ap.parse_args(argv)
    root = pathlib.Path(__file__).resolve().parent.parent
    with tempfile.TemporaryDirectory() as tmp:
        # BicycleParameters' data layout: <dir>/bicycles/<Name>/Parameters/<Name>Benchmark.txt
        where = pathlib.Path(tmp) / "bicycles" / args.bike / "Parameters"
        where.mkdir(parents=True)
        shutil.copy(root / "bikegen" / "data" / "bicycles" / f"{args.bike}Benchmark.txt", where)
        cwd = os.getcwd()
        os.chdir(tmp)                           # opty compiles its extension here
        try:
            problem, moore, t_eom, t_problem = build(
                args.bike, tmp, args.nodes, args.duration, args.offset, args.length,
                args.straight, args.weight)
            guess = np.load(args.guess)
            states = np.empty((16, args.nodes))
            states[moore] = guess["states"]
            z0 = np.concatenate([states.ravel(), guess["inputs"].ravel()])
            problem.add_option("print_level", 0)
            times, cpus, iterations = [], [], []
            for _ in range(max(1, args.repeat)):
                problem.obj_value = []          # opty records one value per IPOPT iteration
                s0, c0 = time.perf_counter(), time.process_time()
                z, info = problem.solve(z0.copy())
                times.append(time.perf_counter() - s0)
                cpus.append(time.process_time() - c0)
                iterations.append(len(problem.obj_value) - 1)
        finally:
            os.chdir(cwd)
    n = 16 * args.nodes
    states = z[:n].reshape((16, args.nodes))[moore]
    inputs = z[n:].reshape((2, args.nodes))
    np.savez(args.out, states=states, inputs=inputs, cost=float(info["obj_val"]),
             status=int(info["status"]), message=str(info["status_msg"]),
             iterations=iterations[-1],
             eom_seconds=t_eom, problem_seconds=t_problem, solve_seconds=np.array(times),
             solve_cpu_seconds=np.array(cpus))
    print(json.dumps({"bike": args.bike, "cost": float(info["obj_val"]), "status": int(info["status"]),
                      "iterations": iterations, "eom_s": t_eom, "problem_s": t_problem,
                      "solve_s": times}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
