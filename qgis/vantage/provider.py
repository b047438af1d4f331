"""The vantage Processing provider: one algorithm per CLI command, and the CLI's location."""
from qgis.core import QgsProcessingProvider

from .algorithms import ALGORITHMS
from . import cli


class VantageProvider(QgsProcessingProvider):
    def id(self):
        return "vantage"

    def name(self):
        return "vantage"

    def longName(self):  # noqa: N802
        return "vantage (drone camera coverage)"

    def load(self):
        cli.register_setting()
        self.refreshAlgorithms()
        return True

    def unload(self):
        cli.remove_setting()

    def loadAlgorithms(self):  # noqa: N802
        for alg in ALGORITHMS:
            self.addAlgorithm(alg())
