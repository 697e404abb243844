"""From validated specs to checked meshes: the builders of every form and what they share.

Glossary — one name per idea, used the same way in code, docstrings and messages:

profile
    A closed plane curve in a ring's own frame :math:`(u, v)`: a circle, ellipse, rectangle,
    polygon or given points (:mod:`tubejoin.geometry.profiles`).
section
    A profile sampled at a ring's vertex count and placed in 3-D: its points, their normals
    and the fraction of the perimeter each sits at (:class:`.sections.Section`).
ring
    The vertices of one section in the mesh; a run's consecutive segments share their rings.
slice
    One biased cubic hermite from start-ring vertex :math:`p_k` to end-ring vertex
    :math:`q_k` (:mod:`.slices`); its tangents point along each tube's axis, with the bias rule's
    length.
staircase
    Which start-ring vertex each slice leaves from and which end-ring vertex it reaches: the
    identity for equal counts, else the pairing's monotone path (:mod:`.pairing`,
    :mod:`tubejoin.geometry.pairing`); a strip's staircase is a
    :class:`~tubejoin.geometry.staircase.Staircase` value.
segment
    Two sections, the staircase between them, the bias rule and the number of rows sampled
    along the slices (:class:`.segment.Segment`): the piece every form is made of.
layout
    How one tube's mesh is made: its outer segments, the inner ones of a hollow tube, sleeves,
    rims and a closed loop's frame shift (:class:`.tube.TubeLayout`). It gives the mesh, the
    structure declared to the checker, the texture coordinates, the volume estimate, the
    failure locator and the bore. Joints, runs, loops, a fitting's parts and bores, and each
    bridged tube (open at both ends onto the input's loops) are each one layout.
joint
    A start ring and an end ring joined by one segment (or an ``arc`` split into exact pieces,
    past 90° or as many as a tolerance needs):
    :mod:`.joint`.
run
    One tube through many rings, from a ``path`` of ports or turtle ``steps``; a closed run is a
    loop (:mod:`.run`, :mod:`.chain`, :mod:`.chain_layout`).
port
    A ring a run passes through (centre, tangent, section), or an open end of a fitting.
loop
    A closed run, genus 1; or, in a mesh to bridge, a closed chain of boundary edges.
part
    One joint or run of a fitting.
fitting
    Parts united into one solid, minus their bores when hollow (:mod:`.parts`): a tee, a wye,
    a cross; its result is an ``Assembly``.
bridge
    Tubes between pairs of a mesh's open boundary loops, each a layout of one segment between
    the loops' own rings, stitched into it by vertex index (:mod:`.bridge`).

The public entry is :func:`.build.build`, above every builder; shared pieces (pairing, volume,
layout, loft) lie below them, so the imports form a DAG (``[tool.importlinter]``).
"""
