# pvbatch check of a distributed run's files (tests/mpi/check_paraview.sh): ParaView opens the
# .pvd series of .pvti and .pvtp pieces, steps through their times, and sees the whole lattice
# and every solute particle: the concentration integrates to the scene's total solute mass at
# every time (the ledger: no face is open), and a contour of it renders.
import json, sys
from paraview.simple import *
from paraview import servermanager as sm
fields_pvd, solute_pvd, png = sys.argv[1], sys.argv[2], sys.argv[3]
fields = PVDReader(FileName=fields_pvd)
solute = PVDReader(FileName=solute_pvd)
times = list(fields.TimestepValues)
masses, points, particles = [], [], []
for t in times:
    fields.UpdatePipeline(t)
    solute.UpdatePipeline(t)
    points.append(fields.GetDataInformation().GetNumberOfPoints())
    particles.append(solute.GetDataInformation().GetNumberOfPoints())
    image = sm.Fetch(fields)
    c = image.GetPointData().GetArray('concentration')
    h = image.GetSpacing()[0]
    masses.append(sum(c.GetValue(k) for k in range(c.GetNumberOfTuples())) * h ** 3)
contour = Contour(Input=fields, ContourBy=['POINTS', 'concentration'], Isosurfaces=[0.02])
view = CreateView('RenderView')
view.ViewSize = [480, 360]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.Background = [1, 1, 1]
view.OrientationAxesVisibility = 0
display = Show(contour, view)
ColorBy(display, None)
display.DiffuseColor = [0.1, 0.3, 0.8]
view.ViewTime = times[-1]
ResetCamera(view)
Render(view)
SaveScreenshot(png, view, ImageResolution=[480, 360])
print('RWMI_RESULT ' + json.dumps({'times': times, 'points': points, 'particles': particles,
                                   'masses': masses}))
