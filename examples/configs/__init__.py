"""Example contact configurations, installed as package data ``mcwcm.configs`` for ``mcwcm demo``."""
