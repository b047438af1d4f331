"""QGIS plugin entry point: registers the vantage Processing provider."""


def classFactory(iface):  # noqa: N802 (QGIS's name)
    from .plugin import VantagePlugin

    return VantagePlugin(iface)
