"""Test support shipped with cosim: the flyability pytest plugin and its checks."""
