/* tubejoin's 3-D viewer: one mesh payload (tubejoin.preview.page.mesh_payload) drawn with the
   vendored three.js (global THREE). Orbit: left button; pan: right button or shift; zoom: wheel.
   Nothing is fetched: the mesh arrives as base64 typed arrays. */
(function () {
  'use strict';
  var FOV = 35;  /* vertical field of view, degrees */
  var MARGIN = 1.05;  /* the first view stands this much farther back than the sphere's fit */
  var LOOK = [1.6, -2.2, 1.4];  /* from the centre toward the camera of the first view */

  function decode(text, Type) {
    var bytes = Uint8Array.from(atob(text), function (c) { return c.charCodeAt(0); });
    return new Type(bytes.buffer);
  }

  function lines(T, flat, closed, material) {
    var group = new T.Group();
    flat.forEach(function (coords) {
      var geometry = new T.BufferGeometry();
      geometry.setAttribute('position', new T.BufferAttribute(new Float32Array(coords), 3));
      group.add(closed ? new T.LineLoop(geometry, material) : new T.Line(geometry, material));
    });
    return group;
  }

  function button(bar, label, pressed, action) {
    var b = document.createElement('button');
    b.type = 'button';
    b.textContent = label;
    if (pressed !== null) b.setAttribute('aria-pressed', String(pressed));
    b.addEventListener('click', function () {
      var on = action();
      if (on !== undefined) b.setAttribute('aria-pressed', String(on));
    });
    bar.appendChild(b);
    return b;
  }

  /* Draw `payload` in `container` (an element); returns {reset, dispose, canvas}. */
  function create(container, payload) {
    var T = THREE;
    var width = container.clientWidth || 640, height = container.clientHeight || 480;
    var renderer = new T.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(width, height);
    renderer.domElement.className = 'canvas';
    var bar = document.createElement('div');
    bar.className = 'toolbar';
    container.appendChild(bar);
    container.appendChild(renderer.domElement);

    var scene = new T.Scene();
    scene.background = new T.Color(0xf0f0f0);
    var geometry = new T.BufferGeometry();
    geometry.setAttribute('position',
      new T.BufferAttribute(decode(payload.positions, Float32Array), 3));
    geometry.setIndex(new T.BufferAttribute(
      decode(payload.indices, payload.index_bytes === 2 ? Uint16Array : Uint32Array), 1));
    var shaded = T.toCreasedNormals(geometry, Math.PI / 6);
    var mesh = new T.Mesh(shaded, new T.MeshStandardMaterial(
      { color: 0x8aa4c8, roughness: 0.55, metalness: 0.05 }));
    var wire = new T.LineSegments(new T.WireframeGeometry(geometry), new T.LineBasicMaterial(
      { color: 0x1d2b3a, transparent: true, opacity: 0.45 }));
    wire.visible = false;
    /* The construction opaque where it is in front of the surface and faint behind it. */
    var front = new T.LineBasicMaterial({ color: 0xc0392b });
    var behind = new T.LineBasicMaterial(
      { color: 0xc0392b, depthTest: false, transparent: true, opacity: 0.2 });
    var construction = new T.Group();
    [front, behind].forEach(function (material) {
      construction.add(lines(T, payload.loops || [], true, material));
      construction.add(lines(T, payload.lines || [], false, material));
    });
    scene.add(mesh, wire, construction);

    geometry.computeBoundingSphere();
    var sphere = geometry.boundingSphere;
    var radius = Math.max(sphere.radius, 1e-9);
    var camera = new T.PerspectiveCamera(FOV, width / height, radius / 100, radius * 100);
    camera.up.set(0, 0, 1);
    var look = new T.Vector3().fromArray(LOOK).normalize();
    /* The distance at which the bounding sphere fills the narrower of the vertical field v and
       the horizontal field h, tan(h/2) = aspect tan(v/2): r / sin(min(v, h)/2), with a margin. */
    function fitting() {
      var v = camera.fov * Math.PI / 180;
      var h = 2 * Math.atan(Math.tan(v / 2) * camera.aspect);
      return MARGIN * radius / Math.sin(Math.min(v, h) / 2);
    }
    var fitted = fitting();
    camera.position.copy(sphere.center).addScaledVector(look, fitted);
    scene.add(camera);
    scene.add(new T.AmbientLight(0xffffff, 0.9));
    var head = new T.DirectionalLight(0xffffff, 1.6);
    head.position.set(0.3, 0.5, 1);
    camera.add(head);
    var key = new T.DirectionalLight(0xffffff, 0.8);
    key.position.set(-1, 1, 2);
    scene.add(key);

    var controls = new T.OrbitControls(camera, renderer.domElement);
    controls.target.copy(sphere.center);
    controls.screenSpacePanning = true;
    controls.update();
    controls.saveState();
    function draw() { renderer.render(scene, camera); }
    controls.addEventListener('change', draw);
    /* The first view, framed for the canvas's present shape. */
    function reset() {
      controls.reset();
      fitted = fitting();
      camera.position.copy(sphere.center).addScaledVector(look, fitted);
      controls.update();
      draw();
    }

    button(bar, 'Reset view', null, reset);
    button(bar, 'Wireframe', false, function () { wire.visible = !wire.visible; draw(); return wire.visible; });
    if ((payload.loops || []).length + (payload.lines || []).length) {
      button(bar, 'Ports and centre curve', true, function () {
        construction.visible = !construction.visible; draw(); return construction.visible;
      });
    }
    function resize() {
      var w = container.clientWidth || width, h = (container.clientHeight || height) - bar.offsetHeight;
      if (h < 50) h = height;
      renderer.setSize(w, h);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      /* Keep the direction and the zoom relative to the fit: the distance scales with it. */
      var now = fitting();
      camera.position.sub(controls.target).multiplyScalar(now / fitted).add(controls.target);
      fitted = now;
      controls.update();
      draw();
    }
    window.addEventListener('resize', resize);
    resize();
    return {
      canvas: renderer.domElement,
      camera: camera,
      sphere: sphere,
      reset: reset,
      dispose: function () {
        window.removeEventListener('resize', resize);
        controls.dispose();
        geometry.dispose();
        shaded.dispose();
        renderer.dispose();
        container.textContent = '';
      }
    };
  }

  /* The one-mesh page: the payload from a JSON script element, its spec beside the view. */
  function page(viewId, specId, dataId) {
    var payload = JSON.parse(document.getElementById(dataId).textContent);
    var spec = document.getElementById(specId);
    spec.textContent = payload.spec || '';
    spec.hidden = !payload.spec;
    window.tubejoinView = create(document.getElementById(viewId), payload);
  }

  window.TubejoinViewer = { create: create, page: page };
})();
