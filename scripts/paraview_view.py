"""Opens an aerofrac run's VTK export in ParaView: the pressure field beneath, the grains above as
disks of their true radius, at one output time, and saves a PNG.

  aerofrac run --dump-fields --set run.dump_grains=true --out runs/view
  aerofrac export runs/view --format vtk
  pvbatch --force-offscreen-rendering scripts/paraview_view.py runs/view/export view.png [TIME]

TIME (s) picks the output shown (the last one by default; the nearest output to TIME otherwise).
grains.pvd and fields.pvd carry each output's own time, so both show the same output. In the
ParaView GUI: View > Python Shell, then `exec(open("scripts/paraview_view.py").read())` after
setting sys.argv. Needs ParaView's Python (pvbatch or pvpython; Debian's paraview package).
"""
import os
import sys

from paraview.simple import (  # noqa: E402  (ParaView's own module)
    ColorBy, GetActiveViewOrCreate, GetAnimationScene, GetColorTransferFunction,
    PVDReader, Render, ResetCamera, SaveScreenshot, Show)

if len(sys.argv) < 3:
    sys.exit("usage: pvbatch paraview_view.py EXPORT_DIR OUT.png [TIME]")
export, png = sys.argv[1], sys.argv[2]
grains = PVDReader(FileName=os.path.join(export, "grains.pvd"))
fields_pvd = os.path.join(export, "fields.pvd")
fields = PVDReader(FileName=fields_pvd) if os.path.exists(fields_pvd) else None

def steps(reader):
    v = reader.TimestepValues  # a property: a list of times, or one number
    try:
        return [float(t) for t in v] or [0.0]
    except TypeError:
        return [float(v)]


times = steps(grains)
# The two series must be of the same outputs: each file carries its own output's time.
if fields is not None and steps(fields) != times:
    sys.exit(f"paraview_view: grains.pvd has times {times}, fields.pvd {steps(fields)}")
want = float(sys.argv[3]) if len(sys.argv) > 3 else times[-1]
t = min(times, key=lambda v: abs(v - want))
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.AnimationTime = t

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [900, 900]
view.OrientationAxesVisibility = 0
view.Background = [1.0, 1.0, 1.0]
try:  # ParaView 5.10 and later pick the background from a palette unless told
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass

if fields is not None:
    shown = Show(fields, view)
    shown.SetRepresentationType("Surface")
    ColorBy(shown, ("CELLS", "pressure"))
    lut = GetColorTransferFunction("pressure")
    lut.ApplyPreset("Viridis (matplotlib)", True)
    shown.RescaleTransferFunctionToDataRange(True, False)
    shown.Position = [0.0, 0.0, -1e-4]  # beneath the grains, seen from +z

# A disk per grain of its true radius: point Gaussians drawn as plain circles, their radius the
# grain's own (ScaleByArray, no scale function), in world units.
shown = Show(grains, view)
shown.SetRepresentationType("Point Gaussian")
ColorBy(shown, None)
shown.ShaderPreset = "Plain circle"
shown.ScaleByArray = 1
shown.ScaleArrayComponent = ""
shown.SetScaleArray = ["POINTS", "radius"]
shown.UseScaleFunction = 0
shown.GaussianRadius = 1.0
shown.AmbientColor = shown.DiffuseColor = [0.85, 0.85, 0.85]

view.CameraParallelProjection = 1
view.CameraFocalPoint = [0, 0, 0]
view.CameraPosition = [0, 0, 1]
view.CameraViewUp = [0, 1, 0]
ResetCamera(view)
Render(view)
SaveScreenshot(png, view, ImageResolution=[900, 900])
print(f"paraview_view: {png}: t = {t:.6g} s, {len(times)} outputs, grains and fields at the same "
      "times")
