#!/usr/bin/python3
"""Render one snapshot of `dump vtk` to a PNG, offscreen, with VTK's Python (python3-vtk9).

    tools/render_vtk.py dumps/run_grains.5000.vtp -o sample.png --field rotation
    tools/render_vtk.py dumps/run_grains.pvd --step last --contacts -o chains.png
    xvfb-run -a tools/render_vtk.py ...      (no display: Debian's VTK renders through X only)

The grains file (a .vtp, or a .pvd collection with --step) is coloured by a cell field; the
contacts and walls files of the same snapshot are found by name (run_grains.* -> run_contacts.*,
run_walls.*). With --contacts, every contact is a tube whose radius grows with its normal force
(the point array fn that the dump writes at both ends of each line), i.e. the force chains.
Every coloured field has a colour bar in the right margin (the grains' field, and fn with
--contacts), and the top left of the picture names the snapshot: file, step and simulated time
(the Step and TimeValue field data of the .vtp).
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util import numpy_support


def snapshot_file(path, step):
    """The .vtp of a .pvd entry ('last', 'first' or a step index), or the path itself."""
    if not path.endswith(".pvd"):
        return path
    entries = ET.parse(path).getroot().find("Collection").findall("DataSet")
    if not entries:
        sys.exit(f"render_vtk: {path} lists no snapshot")
    index = {"last": -1, "first": 0}.get(step)
    if index is None:
        index = int(step)
    return os.path.join(os.path.dirname(path), entries[index].get("file"))


def sibling(grains_file, block):
    """The file of another block of the same snapshot (run_grains.100.vtp -> run_contacts...)."""
    head, name = os.path.split(grains_file)
    if "grains" not in name:
        return None
    other = os.path.join(head, name.replace("grains", block, 1))
    return other if os.path.exists(other) else None


def read(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        sys.exit(f"render_vtk: cannot read {path}")
    return reader.GetOutput()


def lookup_table(lo, hi, cool_to_warm=True):
    lut = vtk.vtkLookupTable()
    lut.SetTableRange(lo, hi)
    if cool_to_warm:
        lut.SetHueRange(0.667, 0.0)
    lut.Build()
    return lut


def scalar_bar(lut, title, bottom=0.15, height=0.7):
    """A colour legend in the right margin, outside the scene's viewport; bottom and height in
    normalised coordinates of the margin, so that two legends can share it."""
    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle(title)
    bar.SetNumberOfLabels(4)
    bar.SetLabelFormat("%-#.3g")  # short labels: the margin is 15% of the picture
    bar.UnconstrainedFontSizeOn()
    for text in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
        text.SetColor(0, 0, 0)
        text.SetFontSize(16)
        text.ItalicOff()
    bar.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
    bar.SetPosition(0.1, bottom)
    bar.SetWidth(0.45)
    bar.SetHeight(height)
    return bar


def snapshot_time(data):
    """(step, time) of a snapshot from its field data Step and TimeValue (None if absent)."""
    out = []
    for name in ("Step", "TimeValue"):
        array = data.GetFieldData().GetArray(name)
        out.append(array.GetTuple1(0) if array is not None and array.GetNumberOfTuples() else None)
    return out


def caption(text):
    """A line of text at the top left of the scene."""
    actor = vtk.vtkTextActor()
    actor.SetInput(text)
    prop = actor.GetTextProperty()
    prop.SetColor(0, 0, 0)
    prop.SetFontSize(22)
    prop.SetVerticalJustificationToTop()
    actor.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
    actor.SetPosition(0.02, 0.98)
    return actor


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("grains", help="grains .vtp of a snapshot, or the grains .pvd")
    parser.add_argument("-o", "--output", required=True, help="PNG to write")
    parser.add_argument("--field", default="rotation",
                        help="cell field of the grains to colour by (default rotation)")
    parser.add_argument("--component", type=int, default=-1,
                        help="component of a vector field (default: its magnitude)")
    parser.add_argument("--step", default="last", help="with a .pvd: first, last or an index")
    parser.add_argument("--contacts", action="store_true",
                        help="draw the contacts as tubes sized and coloured by fn")
    parser.add_argument("--tube", type=float, default=0.3,
                        help="tube radius at the largest fn, in units of the mean grain size")
    parser.add_argument("--size", type=int, nargs=2, default=[1200, 1200], metavar=("W", "H"))
    args = parser.parse_args()

    grains_file = snapshot_file(args.grains, args.step)
    grains = read(grains_file)
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(1, 1, 1)
    renderer.SetViewport(0.0, 0.0, 0.85, 1.0)
    legend = vtk.vtkRenderer()
    legend.SetBackground(1, 1, 1)
    legend.SetViewport(0.85, 0.0, 1.0, 1.0)

    array = grains.GetCellData().GetArray(args.field)
    if array is None:
        names = [grains.GetCellData().GetArrayName(k)
                 for k in range(grains.GetCellData().GetNumberOfArrays())]
        sys.exit(f"render_vtk: no cell field '{args.field}' in {grains_file}; fields: "
                 + " ".join(names))
    lo, hi = array.GetRange(args.component)
    if hi <= lo:
        hi = lo + 1.0
    grain_mapper = vtk.vtkPolyDataMapper()
    grain_mapper.SetInputData(grains)
    grain_mapper.SetScalarModeToUseCellFieldData()
    grain_mapper.SelectColorArray(args.field)
    if array.GetNumberOfComponents() > 1:
        if args.component >= 0:
            grain_mapper.GetLookupTable().SetVectorModeToComponent()
            grain_mapper.GetLookupTable().SetVectorComponent(args.component)
        else:
            grain_mapper.GetLookupTable().SetVectorModeToMagnitude()
    grain_mapper.SetLookupTable(lookup_table(lo, hi, cool_to_warm=not args.contacts))
    grain_mapper.SetScalarRange(lo, hi)
    grain_mapper.ScalarVisibilityOn()
    grain_actor = vtk.vtkActor()
    grain_actor.SetMapper(grain_mapper)
    if args.contacts:
        grain_actor.GetProperty().SetOpacity(0.35)  # let the chains show through
    renderer.AddActor(grain_actor)

    # Outline of every grain, thin and dark, so that touching grains stay distinct.
    edges = vtk.vtkExtractEdges()
    edges.SetInputData(grains)
    edge_mapper = vtk.vtkPolyDataMapper()
    edge_mapper.SetInputConnection(edges.GetOutputPort())
    edge_mapper.ScalarVisibilityOff()
    edge_actor = vtk.vtkActor()
    edge_actor.SetMapper(edge_mapper)
    edge_actor.GetProperty().SetColor(0.2, 0.2, 0.2)
    renderer.AddActor(edge_actor)

    size_array = grains.GetCellData().GetArray("size")
    mean_size = 1.0
    if size_array is not None and size_array.GetNumberOfTuples() > 0:
        mean_size = float(numpy_support.vtk_to_numpy(size_array).mean())

    fn_bar = False
    contacts_file = sibling(grains_file, "contacts") if args.contacts else None
    if args.contacts and contacts_file is None:
        sys.exit(f"render_vtk: no contacts file beside {grains_file}")
    if contacts_file:
        contacts = read(contacts_file)
        if contacts.GetNumberOfCells() > 0:
            fn_lo, fn_hi = contacts.GetPointData().GetArray("fn").GetRange()
            fn_hi = max(fn_hi, 1e-300)
            contacts.GetPointData().SetActiveScalars("fn")
            tubes = vtk.vtkTubeFilter()
            tubes.SetInputData(contacts)
            # By Scalar maps fn from its minimum to its maximum onto radii from Radius to
            # Radius * RadiusFactor: the weakest contact a hairline, the strongest `tube` sizes.
            thinnest = 0.02 * mean_size
            tubes.SetVaryRadiusToVaryRadiusByScalar()
            tubes.SetRadius(thinnest)
            tubes.SetRadiusFactor(max(args.tube * mean_size / thinnest, 1.0))
            tubes.SetNumberOfSides(8)
            tubes.CappingOn()
            tube_mapper = vtk.vtkPolyDataMapper()
            tube_mapper.SetInputConnection(tubes.GetOutputPort())
            tube_mapper.SetScalarModeToUsePointFieldData()
            tube_mapper.SelectColorArray("fn")
            tube_mapper.SetLookupTable(lookup_table(0.0, fn_hi))
            tube_mapper.SetScalarRange(0.0, fn_hi)
            tube_actor = vtk.vtkActor()
            tube_actor.SetMapper(tube_mapper)
            renderer.AddActor(tube_actor)
            # Both colourings get a legend: fn below, the grains' field above.
            legend.AddActor2D(scalar_bar(tube_mapper.GetLookupTable(), "fn [N]", 0.06, 0.4))
            fn_bar = True

    walls_file = sibling(grains_file, "walls")
    if walls_file:
        wall_actor = vtk.vtkActor()
        wall_mapper = vtk.vtkPolyDataMapper()
        wall_mapper.SetInputData(read(walls_file))
        wall_mapper.ScalarVisibilityOff()
        wall_actor.SetMapper(wall_mapper)
        wall_actor.GetProperty().SetColor(0, 0, 0)
        wall_actor.GetProperty().SetLineWidth(3)
        renderer.AddActor(wall_actor)

    title = args.field if args.component < 0 or array.GetNumberOfComponents() == 1 \
        else f"{args.field}[{args.component}]"
    if fn_bar:
        legend.AddActor2D(scalar_bar(grain_mapper.GetLookupTable(), title, 0.54, 0.4))
    else:
        legend.AddActor2D(scalar_bar(grain_mapper.GetLookupTable(), title))

    step, time = snapshot_time(grains)
    words = [os.path.basename(grains_file)]
    if step is not None:
        words.append(f"step {int(step)}")
    if time is not None:
        words.append(f"t = {time:.6g} s")
    renderer.AddActor2D(caption("   ".join(words)))

    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(*args.size)
    window.AddRenderer(renderer)
    window.AddRenderer(legend)
    renderer.ResetCamera()
    renderer.GetActiveCamera().Zoom(1.15)
    window.Render()
    shot = vtk.vtkWindowToImageFilter()
    shot.SetInput(window)
    shot.ReadFrontBufferOff()
    shot.Update()
    writer = vtk.vtkPNGWriter()
    # Atomic, as every output of Granula: the PNG appears only when complete.
    tmp = os.path.join(os.path.dirname(os.path.abspath(args.output)),
                       "." + os.path.basename(args.output) + ".tmp")
    writer.SetFileName(tmp)
    writer.SetInputConnection(shot.GetOutputPort())
    writer.Write()
    os.replace(tmp, args.output)
    print(f"render_vtk: wrote {args.output} ({grains.GetNumberOfCells()} grains)")


if __name__ == "__main__":
    main()
