"""The labs of a tree, from their folders: labs/NN-topic, in number order.

The one listing the tools share (tools/new_lab.py, tools/window_screenshots.py,
tools/student-kit/make_kit.py); nothing keeps a list of labs.
"""
import os
import re

NAME = re.compile(r"^([0-9]{2})-([a-z0-9]+(?:-[a-z0-9]+)*)$")


def labs(root):
    """labs/'s folders named NN-topic, in order."""
    folder = os.path.join(root, "labs")
    return sorted(d for d in os.listdir(folder) if NAME.match(d) and os.path.isdir(os.path.join(folder, d)))
