#!/usr/bin/env python3
"""lbm_kernels has no series (its rows are exact comparisons); nothing to plot.
Usage: plot.py <results_dir> <out_dir>"""
import os
import sys

if __name__ == "__main__":
    os.makedirs(sys.argv[2], exist_ok=True)
