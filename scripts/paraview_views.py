"""Pictures of a run's last snapshot with ParaView (docs/outputs.md, "ParaView recipe").

usage: pvpython scripts/paraview_views.py RUN_DIR OUT.png
       (on a machine without a display: xvfb-run -a pvpython --force-offscreen-rendering ...)
Rigid disks are drawn as filled grey circles scaled by their radius, with the force chains over
them (the contacts that carry force, coloured by normal force); deformable grains as
their meshes coloured by the volumetric strain -ln J. Needs Debian's paraview (pvpython).
"""
import os
import sys

from paraview import servermanager
from paraview.simple import (ColorBy, CreateView, ExtractBlock, GetColorTransferFunction, GetScalarBar, Glyph,
                             OpenDataFile, Render, SaveScreenshot, Show, Threshold)

run, png = sys.argv[1], sys.argv[2]
reader = OpenDataFile(os.path.join(run, "snapshots.pvd"))
t = max(reader.TimestepValues) if reader.TimestepValues else 0.
reader.UpdatePipeline(t)
data = servermanager.Fetch(reader)
names = [data.GetMetaData(i).Get(data.NAME()) for i in range(data.GetNumberOfBlocks())]

view = CreateView("RenderView")
view.ViewSize = [1000, 1000]
view.ViewTime = t
view.OrientationAxesVisibility = 0
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass


def block(name):
    e = ExtractBlock(Input=reader)
    try:
        e.Selectors = ["/Root/" + name]  # ParaView >= 5.10
    except AttributeError:
        e.BlockIndices = [names.index(name) + 1]
    return e


if "grains" in names:
    disks = Glyph(Input=block("grains"), GlyphType="2D Glyph")
    disks.GlyphType.GlyphType = "Circle"
    disks.GlyphType.Filled = 1
    disks.OrientationArray = ["POINTS", "No orientation array"]
    disks.ScaleArray = ["POINTS", "radius"]
    disks.ScaleFactor = 2.0
    disks.GlyphMode = "All Points"
    d = Show(disks, view)
    d.ColorArrayName = ["POINTS", ""]
    d.AmbientColor = d.DiffuseColor = [0.82, 0.82, 0.82]
if "deformable" in names:
    mesh = Show(block("deformable"), view)
    ColorBy(mesh, ("CELLS", "volumetric_strain"))
    lut = GetColorTransferFunction("volumetric_strain")
    lut.ApplyPreset("Grayscale", True)
    lut.InvertTransferFunction()
    mesh.SetScalarBarVisibility(view, True)
    b = data.GetBlock(names.index("deformable"))
    while b.IsA("vtkMultiBlockDataSet"):  # a PVD part is a multiblock of its pieces
        b = b.GetBlock(0)
    eps = b.GetCellData().GetArray("volumetric_strain").GetRange()
    lut.RescaleTransferFunction(0., max(1e-6, eps[1]))
# Only the contacts that carry force (a closed contact at rest may carry none).
carrying = Threshold(Input=block("contacts"), Scalars=["CELLS", "normal_force"])
try:
    carrying.ThresholdMethod = "Above Upper Threshold"  # ParaView >= 5.10
    carrying.UpperThreshold = 1e-12
except AttributeError:
    carrying.ThresholdRange = [1e-12, 1e300]
chains = Show(carrying, view)
ColorBy(chains, ("CELLS", "normal_force"))
GetColorTransferFunction("normal_force").ApplyPreset("Reds", True)
GetColorTransferFunction("normal_force").InvertTransferFunction()  # strong chains dark
chains.LineWidth = 2.5
chains.SetScalarBarVisibility(view, True)
walls = Show(block("walls"), view)
walls.ColorArrayName = ["POINTS", ""]
walls.AmbientColor = walls.DiffuseColor = [0, 0, 0]
walls.LineWidth = 3
def bar(name, title):
    b = GetScalarBar(GetColorTransferFunction(name), view)
    b.Title, b.ComponentTitle = title, ""
    b.TitleColor = b.LabelColor = [0, 0, 0]
    b.TitleFontSize = b.LabelFontSize = 14


bar("normal_force", "normal force [N/m]")
if "deformable" in names:
    bar("volumetric_strain", "-ln J")
view.ResetCamera()
view.InteractionMode = "2D"
Render(view)
SaveScreenshot(png, view, ImageResolution=[1000, 1000])
print("wrote", png)
