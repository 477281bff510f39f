// Probe of a replay page, for tests/test_playback.py: appended to a copy of the page, it reads the
// page's own three.js scene and layout, and writes what it finds as JSON into a <pre> element whose
// id is mcwcm-probe (Chromium's --dump-dom prints it). PROBE_TIMES (seconds into the animation) and PROBE_ALLOWANCE
// (metres) are filled in by the test. Only meshes drawn count (Pinocchio also loads the robot's
// collision meshes, hidden); the probe waits until the meshes, loaded asynchronously, stop coming.
//
// At each time, through the page's time control (the slider, after pausing with its button):
// - robot_box: the screen box [left, top, right, bottom] (CSS px) of the robot's mesh vertices;
// - hidden: the share of those vertices that a scene block hides from the camera (the sight line
//   from the eye enters a block more than PROBE_ALLOWANCE before the vertex);
// - card, card_box: the phase card's text and screen box, and canvas_box the 3-D view's.
// Once: the time control (slider, button) with its box, whether it is on top where it is drawn
// (document.elementFromPoint), its range, and whether the animation was playing before the pause.
(async function () {
  const times = PROBE_TIMES, allowance = PROBE_ALLOWANCE, THREE = MeshCat.THREE;
  const out = document.createElement("pre");
  out.id = "mcwcm-probe";
  const sleep = (ms) => new Promise((done) => setTimeout(done, ms));
  const box = (el) => { const r = el.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; };
  const shown = (o) => { for (; o; o = o.parent) { if (!o.visible) return false; } return true; };
  const meshes = (path) => {
    const list = [];
    viewer.scene_tree.find(path).object.traverse((o) => { if (o.isMesh && shown(o)) list.push(o); });
    return list;
  };
  const result = {};
  try {
    let robot = [], before = -1;
    for (let i = 0; i < 200 && (robot.length === 0 || robot.length !== before); i++) {
      before = robot.length;
      await sleep(500);
      robot = meshes(["meshcat", "robot"]);
    }
    const blocks = meshes(["meshcat", "scene"]);
    const slider = document.getElementById("mcwcm-time"), button = document.getElementById("mcwcm-play");
    const card = document.getElementById("mcwcm-phase");
    result.meshes = robot.length;
    result.blocks = blocks.length;
    if (slider && button) {
      const r = slider.getBoundingClientRect();
      const top = document.elementFromPoint((r.left + r.right) / 2, (r.top + r.bottom) / 2);
      result.control = {box: box(slider), on_top: top === slider, max: parseFloat(slider.max),
                        button_box: box(button), was_playing: viewer.animator.playing};
      button.click();
      result.control.paused = !viewer.animator.playing;
    }
    const canvas = viewer.renderer.domElement, raycaster = new THREE.Raycaster();
    result.times = [];
    for (const t of times) {
      if (slider) {
        slider.value = String(t);
        slider.dispatchEvent(new Event("input"));
      } else {
        viewer.animator.seek(t);
      }
      await sleep(300);
      viewer.scene.updateMatrixWorld(true);
      const camera = viewer.camera, eye = new THREE.Vector3().setFromMatrixPosition(camera.matrixWorld);
      const c = canvas.getBoundingClientRect();
      let left = Infinity, top = Infinity, right = -Infinity, bottom = -Infinity, seen = 0, hidden = 0;
      const v = new THREE.Vector3(), d = new THREE.Vector3();
      for (const mesh of robot) {
        const position = mesh.geometry.attributes.position;
        for (let i = 0; i < position.count; i += 25) {
          v.fromBufferAttribute(position, i).applyMatrix4(mesh.matrixWorld);
          d.subVectors(v, eye);
          const distance = d.length();
          raycaster.set(eye, d.normalize());
          raycaster.far = Math.max(distance - allowance, 0);
          if (raycaster.intersectObjects(blocks, false).length) hidden++;
          seen++;
          const p = v.clone().project(camera);
          const x = c.left + (p.x + 1) / 2 * c.width, y = c.top + (1 - p.y) / 2 * c.height;
          left = Math.min(left, x); right = Math.max(right, x); top = Math.min(top, y); bottom = Math.max(bottom, y);
        }
      }
      result.times.push({t: t, robot_box: [left, top, right, bottom], vertices: seen, hidden: hidden / Math.max(seen, 1),
                         card: card ? card.textContent : null, card_box: card ? box(card) : null, canvas_box: box(canvas)});
    }
  } catch (e) {
    result.error = String(e && e.stack || e);
  }
  out.textContent = JSON.stringify(result);
  document.body.appendChild(out);
})();
