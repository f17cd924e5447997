"""The benchmarks are plain scripts run by hand (see README.md here): pytest never collects them."""

collect_ignore_glob = ["*.py"]
