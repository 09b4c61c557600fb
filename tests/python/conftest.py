"""Shared fixtures: a small paper-style training set rendered by grasp.synthetic (4 classes ×
12 views at 30°, 320×240 frames, a 25×25 feature grid) and a context trained on it."""

import numpy as np
import pytest

import grasp
import grasp.synthetic as gs

CAMERA = gs.Camera(width=320, height=240, focal=280.0)
OPTIONS_GRID = 25


def train_options():
    return grasp.TrainOptions(grid_size=OPTIONS_GRID)


def scene(name="mug", x=0.62, y=0.04, theta=1.1, seed=11):
    """(xyz, p_g) of a trained shape at a placement."""
    o = gs.shapes()[name].placed(x=x, y=y, theta=theta)
    xyz, labels = gs.render(o, CAMERA, gs.Noise(0.0015, 0.002, seed), labels=True)
    return xyz, gs.grasp_point(xyz, o, labels)


@pytest.fixture(scope="session")
def dataset():
    return gs.training_set(views=12, demo_views=12, camera=CAMERA)


@pytest.fixture(scope="session")
def trained(dataset):
    ctx = grasp.Context(seed=3)
    ctx.train(dataset, train_options())
    return ctx
