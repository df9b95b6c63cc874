"""A learned policy beside the fuzzy controllers: a linear numpy policy trained on
iaofc.gym.NavigationVectorEnv by IAO (iaofc.optim.minimize as a neuro-evolution search), then
scored with the paper's Table 1 and Table 7 (IAO-tuned) IT2 controllers by the same code
(iaofc.sim.run_batch with iaofc.sim.PolicyController).

The policy maps the 6 observations (DLF, DF, DRF, AngleGoal, DistanceGoal, Turn) and a bias to
(v, omega) through tanh: 14 weights. The objective of a population is evaluated in one vector
env: every individual drives the same training episodes (the built-in maps, sensor noise),
all in lockstep, and scores the mean episode cost (docs/sim.md, Cost: the tuning cost).
Evaluation: the built-in maps with fresh noise seeds, random maps none of them was tuned or
trained on, and iaofc.sim.barn.evaluate on the 50 BARN test worlds: the challenge's protocol
(the Jackal preset with its laser, 1 m success radius, 100 s) with guidance="goal" (each
controller steers toward the goal; no global path), since the policy was trained without one.

    python examples/gym_policy_search.py [--out out/gym_policy_search] [--iters 30] [--pop 16]
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

import iaofc.gym as igym
import iaofc.optim as optim
import iaofc.sim as sim
from iaofc._io import atomic_savefig, atomic_write_text
from iaofc.fuzzy import paper_controller

OBS, ACT = 6, 2
DIM = (OBS + 1) * ACT
NOISE = dict(noise_sigma=0.02)
MAX_STEPS = 600


def actions(theta: np.ndarray, obs: np.ndarray) -> np.ndarray:
    """Linear policy(ies): theta (D,) for all rows, or (rows, D) one per row."""
    t = np.asarray(theta, np.float64)
    W = t[..., :OBS * ACT].reshape(*t.shape[:-1], OBS, ACT)
    b = t[..., OBS * ACT:]
    z = np.einsum("...i,...ij->...j", obs.astype(np.float64), W) + b
    return np.tanh(z).astype(np.float32)


class Objective:
    """Mean episode cost of each policy of a population over the training episodes, run in one
    NavigationVectorEnv (pop x episodes robots; one native call per step)."""

    def __init__(self, maps: list, seeds: list[int]):
        self.maps, self.seeds = maps, seeds
        self.env_cache: dict[int, igym.NavigationVectorEnv] = {}
        self.env_steps = 0

    def __call__(self, X: np.ndarray) -> np.ndarray:
        pop, n_ep = X.shape[0], len(self.maps) * len(self.seeds)
        n = pop * n_ep
        env = self.env_cache.get(n)
        if env is None:
            env = self.env_cache[n] = igym.NavigationVectorEnv(n, self.maps, max_steps=MAX_STEPS, **NOISE)
        # Every individual gets the same episodes: each (map, seed) pair.
        maps = np.tile(np.repeat(np.arange(len(self.maps)), len(self.seeds)), pop)
        seeds = np.tile(np.tile(self.seeds, len(self.maps)), pop)
        obs, _ = env.reset(seed=seeds.tolist(), options={"map": maps})
        theta = np.repeat(X, n_ep, axis=0)
        cost = np.full(n, np.nan)
        done = np.zeros(n, bool)
        while not done.all():
            obs, _, term, trunc, info = env.step(actions(theta, obs))
            self.env_steps += int((~done).sum())
            if "_cost" in info:
                new = info["_cost"] & ~done
                cost[new] = info["cost"][new]
                done |= new
        return cost.reshape(pop, n_ep).mean(axis=1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/gym_policy_search",
                    help="output folder (default out/gym_policy_search)")
    ap.add_argument("--iters", type=int, default=30, help="IAO iterations (default 30)")
    ap.add_argument("--pop", type=int, default=16, help="IAO population (default 16)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the search and the episodes (default 0)")
    ap.add_argument("--barn-runs", type=int, default=2, help="runs per BARN test world (0: skip BARN)")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()

    train_maps = [sim.load_map(n) for n in sim.builtin_maps()]
    objective = optim.vectorized(Objective(train_maps, seeds=[0, 1]))
    res = optim.minimize(objective, [(-3.0, 3.0)] * DIM, method="IAO", pop_size=args.pop, max_iter=args.iters,
                         seed=args.seed)
    t_train = time.perf_counter() - t0
    theta = res.x
    print(f"IAO: best training cost {res.fun:.3f} after {res.nit} iterations, {res.nfev} policies, "
          f"{objective.env_steps:,} env-steps, {t_train:.1f} s")

    # Evaluation: the built-in maps with fresh seeds, and unseen random maps.
    learned = sim.PolicyController(lambda o: actions(theta, o), name="linear policy (IAO)")
    controllers = [paper_controller(1), paper_controller(7), learned]
    labels = ["IT2 Table 1", "IT2 Table 7 (IAO-tuned)", "linear policy (IAO)"]
    eval_seeds = list(range(100, 108))
    builtin = sim.run_batch(train_maps, controllers, seeds=eval_seeds, max_steps=MAX_STEPS, trace=True, **NOISE)
    random_maps = [sim.random_map(s) for s in range(500, 508)]
    unseen = sim.run_batch(random_maps, controllers, seeds=[0], max_steps=MAX_STEPS, **NOISE)
    barn_results = []
    if args.barn_runs:
        from iaofc.sim import barn

        for c in controllers:
            barn_results.append(barn.evaluate(c, worlds="test", runs=args.barn_runs, guidance="goal", progress=False))
    summary = {"train": {"cost": float(res.fun), "nit": int(res.nit), "nfev": int(res.nfev),
                         "env_steps": objective.env_steps, "seconds": round(t_train, 1), "theta": theta.tolist()},
               "eval": {}}
    print(f"{'':26s} {'built-in: cost':>15s} {'success':>8s} {'random maps: cost':>18s} {'success':>8s}")
    for c, name in enumerate(labels):
        row = {"builtin_cost": float(builtin.mean_cost()[c]), "builtin_success": float(builtin.success_rate()[c]),
               "random_cost": float(unseen.mean_cost()[c]), "random_success": float(unseen.success_rate()[c])}
        if barn_results:
            sm = barn_results[c].summary
            row.update(barn_metric=float(sm["Avg Metric"]), barn_success=float(sm["Avg Success"]))
        summary["eval"][name] = row
        print(f"{name:26s} {row['builtin_cost']:15.3f} {row['builtin_success']:8.2f} {row['random_cost']:18.3f} "
              f"{row['random_success']:8.2f}" + (f"   BARN test: metric {row['barn_metric']:.3f}, success "
                                                 f"{row['barn_success']:.2f}" if barn_results else ""))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 6 if barn_results else 5, figsize=(26 if barn_results else 22, 4.6))
    axes[0].plot(np.arange(1, len(res.history) + 1), res.history)
    axes[0].set(xlabel="IAO iteration", ylabel="best mean training cost", title="training (vector env)")
    for mi, m in enumerate(train_maps):
        eps = [builtin[c, mi, 0] for c in range(len(controllers))]
        sim.plotting.plot_map(m, eps, labels, ax=axes[1 + mi], title=f"{m.name} (seed {eval_seeds[0]})")
    x = np.arange(len(labels))
    axes[4].bar(x - 0.2, builtin.mean_cost(), 0.4, label="built-in maps, 8 seeds")
    axes[4].bar(x + 0.2, unseen.mean_cost(), 0.4, label="8 unseen random maps")
    axes[4].set_xticks(x, ["Table 1", "Table 7", "linear"], fontsize=9)
    axes[4].set(ylabel="mean cost (lower is better; failures >= 10)", title="evaluation (run_batch)")
    axes[4].set_ylim(0, 1.08 * max(float(np.max(builtin.mean_cost())), float(np.max(unseen.mean_cost()))))
    axes[4].legend(fontsize=8, loc="upper left")  # over Table 1's lower bars, not Table 7's
    if barn_results:
        met = [float(b.summary["Avg Metric"]) for b in barn_results]
        suc = [float(b.summary["Avg Success"]) for b in barn_results]
        axes[5].bar(x - 0.2, met, 0.4, label="Avg Metric")
        axes[5].bar(x + 0.2, suc, 0.4, label="Avg Success")
        axes[5].set_xticks(x, ["Table 1", "Table 7", "linear"], fontsize=9)
        # Two title lines: one is wider than the panel. The headroom keeps a bar of 1 inside.
        axes[5].set(title=f"BARN test worlds\n(barn.evaluate, {args.barn_runs} run(s), goal guidance)",
                    ylim=(0, 1.05))
        axes[5].legend(fontsize=8)
    fig.tight_layout()
    atomic_savefig(fig, out / "gym_policy_search.png", dpi=90)  # bbox "tight": nothing clipped
    summary["seconds_total"] = round(time.perf_counter() - t0, 1)
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=2))
    print(f"wrote {out / 'gym_policy_search.png'} and summary.json; total {summary['seconds_total']} s")


if __name__ == "__main__":
    main()
