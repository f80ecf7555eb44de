"""Jinja2 templates of reqtool's reports, installed as the package ``reqtool.templates``."""
