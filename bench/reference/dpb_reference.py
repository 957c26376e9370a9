"""NumPy reference for the computations dpb's benchmarks time.

`ask` is the DPB score of eq. (4), |Xᵀθ̂| + α‖X‖_{V⁻¹}, over every candidate with the top-b by
partial selection, in the three vectorised forms research code uses (`ASK_VARIANTS`);
`tell` adds a batch of answers to V_t and re-solves the discounted logistic MLE of eq. (5) by
projected Newton from the previous θ̂ (the newest `exact_answers` answers one by one, the older ones
through their Taylor model), as dpb's `preference_bandit::tell` does. Only NumPy
(Debian's python3-numpy, run with /usr/bin/python3).
"""

import numpy as np


def _top(score, b):
    """The b best indices, best first, ties to the lower index (as dpb ranks)."""
    top = np.argpartition(-score, b - 1)[:b] if b < score.size else np.arange(score.size)
    order = np.lexsort((top, -score[top]))
    return top[order]


def ask_cholesky(X, theta, V, alpha, b):
    """‖X‖_{V⁻¹} = ‖L⁻¹X‖ with V = LLᵀ (LAPACK solve on the factor)."""
    L = np.linalg.cholesky(V)
    Y = np.linalg.solve(L, X)
    score = np.abs(theta @ X) + alpha * np.sqrt(np.einsum("ij,ij->j", Y, Y))
    top = _top(score, b)
    return top, score[top]


def ask_solve(X, theta, V, alpha, b):
    """‖X‖²_{V⁻¹} = Xᵀ(V⁻¹X) with one LAPACK solve for all candidates."""
    Z = np.linalg.solve(V, X)
    score = np.abs(theta @ X) + alpha * np.sqrt(np.einsum("ij,ij->j", X, Z))
    top = _top(score, b)
    return top, score[top]


def ask_inverse(X, theta, V, alpha, b):
    """The explicit inverse, as much research code writes it."""
    W = np.linalg.inv(V)
    score = np.abs(theta @ X) + alpha * np.sqrt(np.sum(X * (W @ X), axis=0))
    top = _top(score, b)
    return top, score[top]


ASK_VARIANTS = {"cholesky": ask_cholesky, "solve": ask_solve, "inverse": ask_inverse}


def _mean_and_slope(z):
    e = np.exp(-np.abs(z))
    inv = 1.0 / (1.0 + e)
    return np.where(z >= 0.0, inv, e * inv), e * inv * inv


def _objective(X, R, w, lam, theta, model):
    z = theta @ X
    b, Q, _ = model
    return (np.sum(w * (np.maximum(z, 0.0) + np.log1p(np.exp(-np.abs(z))) - R * z)) + 0.5 * lam * theta @ theta
            + b @ theta + 0.5 * theta @ Q @ theta)


def _evaluate(X, R, w, lam, S, theta, model):
    """Gradient of eq. (5) with the model term b + Qθ, slopes, and the KKT residual with the best
    multiplier on the sphere."""
    mean, slope = _mean_and_slope(theta @ X)
    b, Q, _ = model
    g = X @ (w * (mean - R)) + lam * theta + b + Q @ theta
    nu, residual = 0.0, np.linalg.norm(g)
    if abs(np.linalg.norm(theta) - S) <= 1e-12 * S:
        nu = max(0.0, -(g @ theta) / (theta @ theta))
        residual = np.linalg.norm(g + nu * theta)
    return g, w * slope, nu, residual


def _ball_minimiser(H, g, theta, S):
    """The minimiser over ‖θ‖ ≤ S of the quadratic model at θ (secular equation on the sphere)."""
    target = theta - np.linalg.solve(H, g)
    if np.linalg.norm(target) <= S:
        return target
    lam, Q = np.linalg.eigh(H)
    coef = Q.T @ (H @ theta - g)
    nu = 0.0
    for _ in range(100):
        inv = 1.0 / (lam + nu)
        norm = np.sqrt(np.sum(coef**2 * inv**2))
        psi = 1.0 / S - 1.0 / norm
        dnorm = -np.sum(coef**2 * inv**3) / norm
        nxt = nu - psi / (dnorm / norm**2)
        if not nxt > nu:
            break
        nu = nxt
    return Q @ (coef / (lam + nu))


def discounted_mle(X, R, w, lam, S, start, model, tolerance=1e-13):
    """Eq. (5) plus the quadratic model (b, Q, scale) of older answers, by projected Newton: full
    steps while they halve the KKT residual, else Armijo."""
    scale = 1.0 + np.sum(w * np.linalg.norm(X, axis=0)) + model[2]
    theta = start.copy()
    if np.linalg.norm(theta) > S:
        theta *= S / np.linalg.norm(theta)
    g, h, nu, residual = _evaluate(X, R, w, lam, S, theta, model)
    best = residual
    for _ in range(200):
        if residual <= tolerance * scale:
            return theta, nu
        H = (X * h) @ X.T + lam * np.eye(theta.size) + model[1]
        target = _ball_minimiser(H, g, theta, S)
        tg, th, tnu, tres = _evaluate(X, R, w, lam, S, target, model)
        if tres <= 0.5 * best:
            theta, g, h, nu, residual, best = target, tg, th, tnu, tres, tres
            continue
        if residual <= 1e-7 * scale:
            return theta, nu
        p = target - theta
        slope = g @ p
        f = _objective(X, R, w, lam, theta, model)
        t, nxt = 1.0, target
        while _objective(X, R, w, lam, nxt, model) > f + 1e-4 * t * slope and t > 1e-10:
            t *= 0.5
            nxt = theta + t * p
        theta = nxt
        g, h, nu, residual = _evaluate(X, R, w, lam, S, theta, model)
        best = min(best, residual)
    raise RuntimeError("projected Newton did not converge")


def tell(V, X, R, theta, batch_X, batch_R, gamma, lam, S, horizon, window, modelled, b, Q, model_scale):
    """One batch of answers: V_t updated once per answer (discounted, the oldest leaving at the
    horizon); the answers older than `window` join the Taylor model (b, Q) of the older ones,
    taken at θ̂ (the model discounted by γ^m first); then eq. (5) over the newest `window`
    answers plus the model, warm-started."""
    horizon = int(min(horizon, 2**62))
    window = int(min(window, 2**62))
    modelled = int(modelled)
    d = V.shape[0]
    V = V.copy()
    X = np.concatenate([X, batch_X], axis=1)
    R = np.concatenate([R, batch_R])
    start = X.shape[1] - batch_X.shape[1]
    weight_at_horizon = gamma**horizon
    for k in range(batch_X.shape[1]):
        x = batch_X[:, k]
        if gamma != 1.0:
            V = gamma * V + (1.0 - gamma) * lam * np.eye(d)
        V += np.outer(x, x)
        live = start + k + 1
        if live > horizon:
            old = X[:, live - horizon - 1]
            V -= weight_at_horizon * np.outer(old, old)
    if X.shape[1] > horizon:
        modelled = max(0, modelled - (X.shape[1] - horizon))
        X, R = X[:, -horizon:], R[-horizon:]
    n = X.shape[1]
    first = max(0, n - window)
    model = (b, Q, model_scale)
    if first > 0:
        decay = gamma ** batch_X.shape[1]
        ages = np.arange(n - 1 - modelled, n - 1 - first, -1, dtype=float)
        Xm, Rm, wm = X[:, modelled:first], R[modelled:first], gamma**ages
        z = theta @ Xm
        mean, slope = _mean_and_slope(z)
        c, h = wm * (mean - Rm), wm * slope
        model = (decay * b + Xm @ (c - h * z), decay * Q + (Xm * h) @ Xm.T,
                 decay * model_scale + np.sum(wm * np.linalg.norm(Xm, axis=0)))
    X, R = X[:, first:], R[first:]
    w = gamma ** np.arange(X.shape[1] - 1, -1, -1, dtype=float)
    theta, nu = discounted_mle(X, R, w, lam, S, theta, model)
    return theta, nu, V
