#!/usr/bin/env python3
"""The independent numbers for TP-GMM's EM with one identity frame (docs/algorithms.md §3:
with P = 1, A = I, b = 0 the TP-GMM EM is ordinary GMM EM).

scikit-learn's GaussianMixture runs a fixed number of EM iterations (tol = 0, so it never
stops early) from a stated initialisation on a seeded dataset; the data, the initialisation and
sklearn's result are written to engine/tests/fixtures/gmm_em_sklearn.json, which
`engine/tests/engine/tpgmm.rs` fits with Dyad's EM and compares.

    python3 -m venv /tmp/skl && /tmp/skl/bin/pip install scikit-learn numpy
    /tmp/skl/bin/python tools/gmm_em_fixture.py > engine/tests/fixtures/gmm_em_sklearn.json
"""
import json
import warnings

import numpy as np
import sklearn
from sklearn.exceptions import ConvergenceWarning
from sklearn.mixture import GaussianMixture

rng = np.random.default_rng(20141)
# Three clusters in (t, y1, y2), a time-indexed trajectory-like layout.
centres = np.array([[0.2, 0.0, 0.1], [0.5, 0.3, -0.2], [0.8, 0.1, 0.4]])
scales = np.array([[0.05, 0.04, 0.03], [0.06, 0.02, 0.05], [0.04, 0.05, 0.02]])
x = np.vstack([c + s * rng.standard_normal((40, 3)) for c, s in zip(centres, scales)])
weights0 = np.array([0.3, 0.3, 0.4])
means0 = np.array([[0.1, 0.1, 0.0], [0.45, 0.2, -0.1], [0.9, 0.0, 0.3]])
covs0 = np.array([np.eye(3) * 0.02, np.eye(3) * 0.03, np.eye(3) * 0.01])
iterations = 20
gm = GaussianMixture(
    n_components=3,
    covariance_type="full",
    reg_covar=1e-8,
    max_iter=iterations,
    tol=0.0,
    weights_init=weights0,
    means_init=means0,
    precisions_init=np.array([np.linalg.inv(c) for c in covs0]),
)
with warnings.catch_warnings():
    warnings.simplefilter("ignore", ConvergenceWarning)
    gm.fit(x)
json.dump(
    {
        "produced_by": f"tools/gmm_em_fixture.py, scikit-learn {sklearn.__version__}, numpy {np.__version__}",
        "iterations": iterations,
        "reg": 1e-8,
        "data": x.tolist(),
        "init": {"weights": weights0.tolist(), "means": means0.tolist(), "covariances": covs0.tolist()},
        "weights": gm.weights_.tolist(),
        "means": gm.means_.tolist(),
        "covariances": gm.covariances_.tolist(),
        "lower_bound": gm.lower_bound_,
    },
    __import__("sys").stdout,
    indent=1,
)
