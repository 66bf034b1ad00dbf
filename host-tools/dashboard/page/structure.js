// The structure's drawing: a shear frame whose storeys move with the numerical displacement
// (x_d, the partitioned structure) and the measured one (x_m, the LVDT on the specimen), both
// magnified by one factor chosen from the test's reference peak so that they are visible.
"use strict";

const Structure = (() => {
  const NS = "http://www.w3.org/2000/svg";
  const width = 320, ground = 235, bay = 150, left = 85, limit = 70;

  function element(name, attributes) {
    const node = document.createElementNS(NS, name);
    for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, value);
    return node;
  }

  // A column fixed at both ends bends as a cubic with horizontal tangents at its ends.
  function column(x, y0, y1, shift0, shift1) {
    const middle = (y0 + y1) / 2;
    return `M ${x + shift0} ${y0} C ${x + shift0} ${middle}, ${x + shift1} ${middle}, ${x + shift1} ${y1}`;
  }

  function create(svg, storeys) {
    svg.replaceChildren();
    // Below the label and legend (y 18 and 32), whatever the number of storeys.
    const storeyHeight = Math.min(80, (ground - 52) / storeys);
    svg.appendChild(element("line", {x1: 20, y1: ground, x2: width - 20, y2: ground, stroke: "#455a64", "stroke-width": 3}));
    for (let i = 0; i < 14; ++i)
      svg.appendChild(element("line", {x1: 30 + i * 20, y1: ground + 2, x2: 20 + i * 20, y2: ground + 14, stroke: "#90a4ae"}));
    const layers = {};
    for (const [name, colour, dash] of [["numerical", "#1565c0", ""], ["measured", "#ef6c00", "6 4"]]) {
      const group = element("g", {"data-layer": name});
      const paths = [];
      for (let s = 0; s < storeys; ++s) {
        const y0 = ground - s * storeyHeight, y1 = ground - (s + 1) * storeyHeight;
        const columns = [element("path", {fill: "none", stroke: colour, "stroke-width": 3, "stroke-dasharray": dash}),
                         element("path", {fill: "none", stroke: colour, "stroke-width": 3, "stroke-dasharray": dash})];
        const floor = element("rect", {y: y1 - 7, height: 14, width: bay + 16, fill: name === "numerical" ? colour : "none",
                                       "fill-opacity": 0.85, stroke: colour, "stroke-width": 2, "stroke-dasharray": dash});
        columns.forEach((c) => group.appendChild(c));
        group.appendChild(floor);
        paths.push({columns, floor, y0, y1});
      }
      svg.appendChild(group);
      layers[name] = paths;
    }
    const label = element("text", {x: 20, y: 18, fill: "#56606b", "font-size": 11});
    svg.appendChild(label);
    const legend = element("text", {x: 20, y: 32, "font-size": 11});
    legend.innerHTML = '<tspan fill="#1565c0">■ numerical x_d</tspan>  <tspan fill="#ef6c00">▭ measured x_m</tspan>';
    svg.appendChild(legend);
    return {layers, label, storeys, magnification: 1};
  }

  // `displacements`: {numerical: [per storey], measured: [per storey]}, structure units.
  function update(drawing, displacements) {
    for (const [name, paths] of Object.entries(drawing.layers)) {
      const values = displacements[name] || [];
      let below = 0;
      paths.forEach((p, s) => {
        // A displacement far beyond the reference (a diverging or held test) stays on the drawing.
        const shift = Math.max(-limit, Math.min(limit, (values[s] || 0) * drawing.magnification));
        p.columns[0].setAttribute("d", column(left, p.y0, p.y1, below, shift));
        p.columns[1].setAttribute("d", column(left + bay, p.y0, p.y1, below, shift));
        p.floor.setAttribute("x", left - 8 + shift);
        below = shift;
      });
    }
  }

  // Magnify so that `peak` (the reference peak displacement) moves a storey by 45 px.
  function magnify(drawing, peak, units) {
    drawing.magnification = peak > 0 ? 45 / peak : 1;
    drawing.label.textContent = `displacements x ${drawing.magnification.toPrecision(3)} (1 px = ${(1 / drawing.magnification).toPrecision(2)} ${units})`;
  }

  return {create, update, magnify};
})();
