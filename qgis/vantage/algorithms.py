"""The vantage: algorithms. Each maps Processing parameters onto the CLI's options, runs the CLI
(cli.run) and loads what it wrote: coverage.gpkg's layers, coverage.tif, and the report."""
import os
import shlex

from qgis.core import (QgsProcessing, QgsProcessingAlgorithm, QgsProcessingContext, QgsProcessingException, QgsProcessingOutputFile,
                       QgsProcessingOutputFolder, QgsProcessingParameterCrs, QgsProcessingParameterFile,
                       QgsProcessingParameterFolderDestination, QgsProcessingParameterNumber,
                       QgsProcessingParameterRasterLayer, QgsProcessingParameterString,
                       QgsProcessingParameterVectorLayer, QgsProcessingParameterDefinition, QgsProcessingUtils,
                       QgsRasterLayer, QgsVectorFileWriter, QgsVectorLayer, QgsCoordinateTransformContext)

from . import cli

GPKG_LAYERS = ("holes", "footprints", "legs", "path", "photos", "waypoints")  # drawn bottom to top


class VantageAlgorithm(QgsProcessingAlgorithm):
    """One CLI command. Subclasses set NAME, COMMAND, TITLE, HELP, PLAN_PARAM ("PLAN", "WAYPOINTS"
    or None) and may add parameters in extra_parameters / options in extra_args."""

    NAME = COMMAND = TITLE = HELP = ""
    PLAN_PARAM = "PLAN"
    PLAN_OPTION = "--plan"

    def createInstance(self):  # noqa: N802
        return type(self)()

    def name(self):
        return self.NAME

    def displayName(self):  # noqa: N802
        return self.TITLE

    def group(self):
        return "vantage"

    def groupId(self):  # noqa: N802
        return "vantage"

    def shortHelpString(self):  # noqa: N802
        return self.HELP

    def initAlgorithm(self, config=None):  # noqa: N802
        self.addParameter(QgsProcessingParameterFile("MESH", "Mesh (OBJ, glTF, PLY, …)", optional=True))
        self.addParameter(QgsProcessingParameterRasterLayer("DEM", "DEM", optional=True))
        if self.PLAN_PARAM:
            self.addParameter(QgsProcessingParameterFile(self.PLAN_PARAM, "Flight plan or waypoints CSV"))
        self.addParameter(QgsProcessingParameterVectorLayer("AREA", "Area of interest", [QgsProcessing.TypeVectorPolygon],
                                                            optional=True))
        self.addParameter(QgsProcessingParameterFile("OBSTACLES", "Obstacle footprints (GeoJSON)", optional=True))
        self.addParameter(QgsProcessingParameterCrs("CRS", "CRS of the mesh coordinates", optional=True))
        self.addParameter(QgsProcessingParameterString("ORIGIN", "Origin of the mesh in the CRS (E,N[,U])", optional=True))
        self.addParameter(QgsProcessingParameterNumber("RESOLUTION", "Target resolution (m)",
                                                       QgsProcessingParameterNumber.Double, optional=True, minValue=0.01))
        self.addParameter(QgsProcessingParameterNumber("CAMERA_FOV", "Camera field of view (degrees)",
                                                       QgsProcessingParameterNumber.Double, optional=True, minValue=1,
                                                       maxValue=179))
        self.extra_parameters()
        extra = QgsProcessingParameterString("EXTRA", "Further vantage options", optional=True)
        extra.setFlags(extra.flags() | QgsProcessingParameterDefinition.FlagAdvanced)
        self.addParameter(extra)
        self.addParameter(QgsProcessingParameterFolderDestination("OUTPUT", "Output folder"))
        self.addOutput(QgsProcessingOutputFolder("OUTPUT_FOLDER", "Output folder"))
        self.addOutput(QgsProcessingOutputFile("GPKG", "coverage.gpkg"))
        self.addOutput(QgsProcessingOutputFile("RASTER", "coverage.tif"))
        self.addOutput(QgsProcessingOutputFile("REPORT", "report.html"))

    def extra_parameters(self):
        pass

    def extra_args(self, parameters, context):
        return []

    def _area(self, parameters, context):
        layer = self.parameterAsVectorLayer(parameters, "AREA", context)
        if layer is None:
            return []
        path = layer.source().split("|")[0]
        if path.lower().endswith((".geojson", ".json")) and os.path.isfile(path) and "|" not in layer.source():
            return ["--area", path, "--area-crs", layer.crs().authid() or "local"]
        # Any other layer: written to GeoJSON in its own CRS, named by --area-crs.
        tmp = QgsProcessingUtils.generateTempFilename("vantage_area.geojson")  # Processing's temp folder, removed on exit
        options = QgsVectorFileWriter.SaveVectorOptions()
        options.driverName = "GeoJSON"
        err = QgsVectorFileWriter.writeAsVectorFormatV2(layer, tmp, QgsCoordinateTransformContext(), options)
        if err[0] != QgsVectorFileWriter.NoError:
            raise QgsProcessingException(f"cannot write the area layer as GeoJSON: {err[1]}")
        return ["--area", tmp, "--area-crs", layer.crs().authid()]

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        out = self.parameterAsString(parameters, "OUTPUT", context)
        args = self.COMMAND.split()
        mesh = self.parameterAsFile(parameters, "MESH", context)
        if mesh:
            args += ["--mesh", mesh]
        dem = self.parameterAsRasterLayer(parameters, "DEM", context)
        if dem is not None:
            args += ["--dem", dem.source()]
        if self.PLAN_PARAM:
            args += [self.PLAN_OPTION, self.parameterAsFile(parameters, self.PLAN_PARAM, context)]
        args += self._area(parameters, context)
        obstacles = self.parameterAsFile(parameters, "OBSTACLES", context)
        if obstacles:
            args += ["--obstacles", obstacles]
        crs = self.parameterAsCrs(parameters, "CRS", context)
        if crs.isValid():
            args += ["--crs", crs.authid() or crs.toWkt()]
        origin = self.parameterAsString(parameters, "ORIGIN", context)
        if origin:
            args += ["--origin", origin]
        for name, option in (("RESOLUTION", "--resolution"), ("CAMERA_FOV", "--camera-fov")):
            if parameters.get(name) is not None:
                args += [option, repr(self.parameterAsDouble(parameters, name, context))]
        args += self.extra_args(parameters, context)
        args += shlex.split(self.parameterAsString(parameters, "EXTRA", context) or "")
        args += ["--out", out]
        cli.run(args, feedback)
        return self._load(out, context)

    def _load_on_completion(self, layer, context):
        context.temporaryLayerStore().addMapLayer(layer)
        details = QgsProcessingContext.LayerDetails(layer.name(), context.project(), self.NAME)
        context.addLayerToLoadOnCompletion(layer.id(), details)

    def _load(self, out, context):
        result = {"OUTPUT_FOLDER": out, "OUTPUT": out}
        gpkg = os.path.join(out, "coverage.gpkg")
        if os.path.isfile(gpkg):
            result["GPKG"] = gpkg
            for name in GPKG_LAYERS:
                layer = QgsVectorLayer(f"{gpkg}|layername={name}", f"vantage {name}", "ogr")
                if layer.isValid():
                    self._load_on_completion(layer, context)
        tif = os.path.join(out, "coverage.tif")
        if os.path.isfile(tif):
            result["RASTER"] = tif
            raster = QgsRasterLayer(tif, "vantage coverage", "gdal")
            if raster.isValid():
                style_seen_count(raster)
                self._load_on_completion(raster, context)
        report = os.path.join(out, "report.html")
        if os.path.isfile(report):
            result["REPORT"] = report
        return result


def style_seen_count(raster):
    """Band 1 (seen count) in a colour ramp from 0 (red: never seen) to its maximum (green), as the heatmap reads."""
    from qgis.core import QgsColorRampShader, QgsRasterShader, QgsSingleBandPseudoColorRenderer, QgsStyle

    stats = raster.dataProvider().bandStatistics(1)
    ramp = QgsStyle.defaultStyle().colorRamp("RdYlGn")
    if ramp is None or stats.maximumValue <= 0:
        return
    shader = QgsColorRampShader(0, stats.maximumValue, ramp)
    shader.classifyColorRamp(min(int(stats.maximumValue) + 1, 10))
    raster_shader = QgsRasterShader()
    raster_shader.setRasterShaderFunction(shader)
    raster.setRenderer(QgsSingleBandPseudoColorRenderer(raster.dataProvider(), 1, raster_shader))


class Audit(VantageAlgorithm):
    NAME, COMMAND, TITLE = "audit", "audit", "Audit a flight plan's coverage"
    HELP = "vantage audit: what the camera sees from the plan's waypoints (coverage.json, coverage.tif, coverage.gpkg)."


class Optimize(VantageAlgorithm):
    NAME, COMMAND, TITLE = "optimize", "optimize", "Optimize waypoint altitudes"
    HELP = "vantage optimize: waypoint altitudes refined against measured coverage."


class PlanWaypoints(VantageAlgorithm):
    NAME, COMMAND, TITLE, PLAN_PARAM = "plan_waypoints", "plan waypoints", "Plan waypoints", None
    HELP = "vantage plan waypoints: a waypoint set covering the area."

    def extra_parameters(self):
        self.addParameter(QgsProcessingParameterString("METHOD", "Method (lattice, art-gallery, greedy …)", optional=True))
        self.addParameter(QgsProcessingParameterNumber("ALTITUDE", "Altitude above the surface (m)",
                                                       QgsProcessingParameterNumber.Double, optional=True, minValue=0))

    def extra_args(self, parameters, context):
        args = []
        method = self.parameterAsString(parameters, "METHOD", context)
        if method:
            args += ["--method", method]
        if parameters.get("ALTITUDE") is not None:
            args += ["--altitude", repr(self.parameterAsDouble(parameters, "ALTITUDE", context))]
        return args


class FillGaps(VantageAlgorithm):
    NAME, COMMAND, TITLE = "fill_gaps", "plan fill-gaps", "Fill coverage gaps"
    HELP = "vantage plan fill-gaps: the fewest waypoints added to a plan to reach a target coverage."


class PlanTour(VantageAlgorithm):
    NAME, COMMAND, TITLE, PLAN_PARAM, PLAN_OPTION = "plan_tour", "plan tour", "Plan a tour", "WAYPOINTS", "--waypoints"
    HELP = "vantage plan tour: a flyable (Dubins) tour through the waypoints."

    def extra_parameters(self):
        self.addParameter(QgsProcessingParameterNumber("TURN_RADIUS", "Minimum turning radius (m)",
                                                       QgsProcessingParameterNumber.Double, optional=True, minValue=0))

    def extra_args(self, parameters, context):
        if parameters.get("TURN_RADIUS") is None:
            return []
        return ["--turn-radius", repr(self.parameterAsDouble(parameters, "TURN_RADIUS", context))]


class PlanTrajectory(VantageAlgorithm):
    NAME, COMMAND, TITLE, PLAN_PARAM, PLAN_OPTION = ("plan_trajectory", "plan trajectory", "Plan a trajectory", "WAYPOINTS",
                                                     "--waypoints")
    HELP = "vantage plan trajectory: a smooth timed trajectory through the waypoints."


ALGORITHMS = [Audit, Optimize, PlanWaypoints, FillGaps, PlanTour, PlanTrajectory]
