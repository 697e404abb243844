/* tubejoin's batch catalogue: filter by status, search by name, sort by any column, open a
   joint in 3-D. The rows are in the page; a joint's mesh is a classic script beside it
   (catalogue/mesh-K.js, which calls TubejoinCatalogue.loaded), added only when the joint is
   opened, so a page of thousands of joints loads only its table and the thumbnails in view. */
(function () {
  'use strict';
  var table = document.getElementById('joints');
  var body = table.tBodies[0];
  var rows = Array.prototype.slice.call(body.rows);
  var statusFilter = document.getElementById('status');
  var search = document.getElementById('search');
  var shown = document.getElementById('shown');
  var specs = JSON.parse(document.getElementById('specs').textContent);
  var dialog = document.getElementById('joint');
  var meshes = {}, waiting = {}, current = null;

  function filter() {
    var status = statusFilter.value, words = search.value.trim().toLowerCase();
    var count = 0;
    rows.forEach(function (row) {
      var hide = (status && row.dataset.status !== status) ||
        (words && row.dataset.name.toLowerCase().indexOf(words) < 0);
      row.hidden = !!hide;
      if (!hide) count += 1;
    });
    shown.textContent = count + ' of ' + rows.length + ' shown';
  }

  function sortBy(th) {
    var column = th.cellIndex, numeric = th.dataset.sort === 'number';
    var ascending = th.getAttribute('aria-sort') !== 'ascending';
    Array.prototype.forEach.call(th.parentNode.cells, function (cell) {
      cell.removeAttribute('aria-sort');
    });
    th.setAttribute('aria-sort', ascending ? 'ascending' : 'descending');
    function key(row) {
      var cell = row.cells[column], value = cell.dataset.v !== undefined ? cell.dataset.v : cell.textContent;
      return numeric ? (value === '' ? Infinity : Number(value)) : value.toLowerCase();
    }
    var keyed = rows.map(function (row, i) { return [key(row), i, row]; });
    keyed.sort(function (a, b) {
      var order = a[0] < b[0] ? -1 : a[0] > b[0] ? 1 : a[1] - b[1];
      return ascending ? order : -order;
    });
    var fragment = document.createDocumentFragment();
    keyed.forEach(function (entry) { fragment.appendChild(entry[2]); });
    body.appendChild(fragment);
  }

  /* The viewer's scripts are in the page as text, run when the first joint is opened. */
  function viewer() {
    if (!window.TubejoinViewer) {
      Array.prototype.forEach.call(document.querySelectorAll('script.deferred'), function (kept) {
        var script = document.createElement('script');
        script.textContent = kept.textContent;
        document.head.appendChild(script);
      });
    }
    return window.TubejoinViewer;
  }

  function show(row, payload) {
    if (current) current.dispose();
    current = viewer().create(document.getElementById('joint-view'), payload);
    window.tubejoinView = current;
    dialog.dataset.ready = row.dataset.name;
  }

  function open(row) {
    close();
    dialog.hidden = false;
    document.getElementById('joint-name').textContent = row.dataset.name;
    var message = document.getElementById('joint-message');
    message.textContent = row.dataset.message || '';
    message.hidden = !row.dataset.message;
    var spec = document.getElementById('joint-spec');
    spec.textContent = specs[row.dataset.spec] || '';
    spec.hidden = !spec.textContent;
    var mesh = row.dataset.mesh;
    if (!mesh) return;
    if (meshes[mesh]) { show(row, meshes[mesh]); return; }
    waiting[mesh] = row;
    var script = document.createElement('script');
    script.src = 'catalogue/' + mesh + '.js';
    document.head.appendChild(script);
  }

  function close() {
    if (current) { current.dispose(); current = null; }
    delete dialog.dataset.ready;
    dialog.hidden = true;
  }

  window.TubejoinCatalogue = {
    loaded: function (mesh, payload) {
      meshes[mesh] = payload;
      var row = waiting[mesh];
      delete waiting[mesh];
      if (row && !dialog.hidden && document.getElementById('joint-name').textContent === row.dataset.name) {
        show(row, payload);
      }
    }
  };

  statusFilter.addEventListener('change', filter);
  search.addEventListener('input', filter);
  Array.prototype.forEach.call(table.tHead.rows[0].cells, function (th) {
    if (th.dataset.sort) {
      th.tabIndex = 0;
      th.addEventListener('click', function () { sortBy(th); });
      th.addEventListener('keydown', function (e) { if (e.key === 'Enter') sortBy(th); });
    }
  });
  body.addEventListener('click', function (e) {
    var target = e.target.closest('button.open');
    if (target) open(target.closest('tr'));
  });
  document.getElementById('joint-close').addEventListener('click', close);
  document.addEventListener('keydown', function (e) { if (e.key === 'Escape') close(); });
  filter();
})();
