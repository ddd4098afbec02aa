"""The JAX prototype of the fused RK4 step of a free rod model (``bench_backends.py``).

Run by ``bench_backends.py`` in an interpreter that has jax (not a tenseg dependency)::

    python benchmarks/proto_jax.py prism.npz scatter|dense

It reads the arrays ``bench_backends.py`` wrote, integrates 1000 steps to check the end
state against the compiled core's, times a single run and a ``vmap`` batch of 1,000
copies, and prints one JSON line.  ``scatter``: the node forces and the generalized
forces by ``.at[].add`` (the compiled kernel's loops); ``dense``: by the products with
the dense incidence C_S Psi (XLA's matrix products, no scatter).
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

t_import = time.perf_counter()
import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402

jax.config.update("jax_enable_x64", True)
t_import = time.perf_counter() - t_import


def main() -> None:
    D = np.load(sys.argv[1])
    dense = sys.argv[2] == "dense"
    d, k, nc = int(D["d"]), int(D["k"]), int(D["nc"])
    n, nq = D["c1"].size, nc * d
    c1, c2, v1, v2 = (jnp.asarray(D[a]) for a in ("c1", "c2", "v1", "v2"))
    Y, sa, sb = jnp.asarray(D["Y"]), jnp.asarray(D["sa"]), jnp.asarray(D["sb"])
    kappa, l0 = jnp.asarray(D["kappa"]), jnp.asarray(D["l0"])
    FQ0 = jnp.asarray(D["FQ0"]).reshape(nc, d)
    inv_m, inv_J = jnp.asarray(D["inv_m"]), jnp.asarray(D["inv_J"])
    Psi = np.zeros((n, nc))
    Psi[np.arange(n), D["c1"]] += D["v1"]
    Psi[np.arange(n), D["c2"]] += D["v2"]
    m = D["sa"].size
    Cs = np.zeros((m, n))
    Cs[np.arange(m), D["sa"]] = -1.0
    Cs[np.arange(m), D["sb"]] = 1.0
    A, S0 = jnp.asarray(Cs @ Psi), jnp.asarray(Cs @ D["Y"])

    def rhs(x: jnp.ndarray) -> jnp.ndarray:
        Q, Qd = x[:nq].reshape(nc, d), x[nq:].reshape(nc, d)
        if dense:
            S = A @ Q + S0
        else:
            N = v1[:, None] * Q[c1] + v2[:, None] * Q[c2] + Y
            S = N[sb] - N[sa]
        length = jnp.sqrt(jnp.sum(S * S, axis=1))
        G = (jnp.maximum(kappa * (length - l0), 0.0) / length)[:, None] * S
        if dense:
            FQ = FQ0 - A.T @ G
        else:
            F = jnp.zeros((n, d)).at[sa].add(G).at[sb].add(-G)
            FQ = FQ0 + jnp.zeros((nc, d)).at[c1].add(v1[:, None] * F).at[c2].add(
                v2[:, None] * F)
        FR, FB = FQ[:k], FQ[k:2 * k]
        B, Bd = Q[k:2 * k], Qd[k:2 * k]
        bb = jnp.sum(B * B, axis=1)
        xi = jnp.sum(Bd * Bd, axis=1) / bb + jnp.sum(B * FB, axis=1) * inv_J / bb
        acc = jnp.concatenate([FR * inv_m[:, None], FB * inv_J[:, None] - xi[:, None] * B])
        return jnp.concatenate([x[nq:], acc.ravel()])

    def step(x: jnp.ndarray, h: float) -> jnp.ndarray:
        k1 = rhs(x)
        k2 = rhs(x + 0.5 * h * k1)
        k3 = rhs(x + 0.5 * h * k2)
        k4 = rhs(x + h * k3)
        return x + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)

    def run(x: jnp.ndarray, h: float, steps: int) -> jnp.ndarray:
        return jax.lax.fori_loop(0, steps, lambda i, y: step(y, h), x)

    x0 = jnp.asarray(D["x0"])
    t = time.perf_counter()
    end = jax.jit(run, static_argnums=2)(x0, 1e-4, 1000).block_until_ready()
    compile_s = time.perf_counter() - t
    steps = 200_000
    single = jax.jit(run, static_argnums=2)
    single(x0, 1e-4, steps).block_until_ready()
    rates = []
    for _ in range(3):
        t = time.perf_counter()
        single(x0, 1e-4, steps).block_until_ready()
        rates.append(steps / (time.perf_counter() - t))
    X = jnp.repeat(x0[None], 1000, axis=0)
    batch = jax.jit(jax.vmap(run, in_axes=(0, None, None)), static_argnums=2)
    bsteps = 500
    batch(X, 1e-4, bsteps).block_until_ready()
    brates = []
    for _ in range(3):
        t = time.perf_counter()
        batch(X, 1e-4, bsteps).block_until_ready()
        brates.append(3 * 1000 * bsteps / (time.perf_counter() - t))
    print(json.dumps({"jax": jax.__version__, "import_s": t_import, "compile_s": compile_s,
                      "difference": float(np.max(np.abs(np.asarray(end) - D["xend"]))),
                      "single_steps_per_s": float(np.median(rates)),
                      "batch_rod_steps_per_s": float(np.median(brates))}))


if __name__ == "__main__":
    main()
