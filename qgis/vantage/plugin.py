"""The plugin object: adds the provider to the Processing registry and removes it again."""
from qgis.core import QgsApplication

from .provider import VantageProvider


class VantagePlugin:
    def __init__(self, iface=None):
        self.iface = iface
        self.provider = None

    def initProcessing(self):  # noqa: N802 (QGIS's name; qgis_process calls it headless)
        if self.provider is None:
            self.provider = VantageProvider()
            QgsApplication.processingRegistry().addProvider(self.provider)

    def initGui(self):  # noqa: N802
        self.initProcessing()

    def unload(self):
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
