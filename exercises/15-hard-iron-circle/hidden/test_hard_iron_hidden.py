"""Instructor tests of exercise 15."""

import numpy as np

from imukit.course.expect import close
from imukit.course.student import student

hard_iron = student("hard_iron")
fit_circle = hard_iron.fit_circle
remove_hard_iron = hard_iron.remove_hard_iron


def test_exact_circle():
    t = np.linspace(0, 2 * np.pi, 7, endpoint=False)
    a, b, r = fit_circle(3 + 2 * np.cos(t), -4 + 2 * np.sin(t))
    close(("centre and radius", "центр и радиус"), [a, b, r], [3, -4, 2], 1e-9)


def test_remove():
    close(
        ("removed", "после вычитания"),
        remove_hard_iron([[1.0, 1.0], [2.0, 0.0]], (1.0, 1.0)),
        [[0, 0], [1, -1]],
        1e-12,
        "µT",
    )
