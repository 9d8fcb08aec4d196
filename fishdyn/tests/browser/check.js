// Injected at the top of a copy of report.html by fishdyn/tests/report_html.rs and run in
// headless Chromium: on `load` it checks that every figure decoded, that every link of the
// contents list lands on its section, and collects every console error, uncaught exception,
// failed load and content-security violation since the page began. The verdict is written
// into the page as JSON in a <pre> with the id fishdyn-browser-check, which `--dump-dom` prints.
(function () {
  "use strict";
  const errors = [];
  const consoleError = console.error;
  console.error = function (...args) {
    errors.push("console.error: " + args.map(String).join(" "));
    consoleError.apply(console, args);
  };
  window.addEventListener("error", (e) => {
    const t = e.target;
    if (t && t !== window && t.tagName) {
      errors.push("failed to load <" + t.tagName.toLowerCase() + "> " + (t.alt || t.src || ""));
    } else {
      errors.push("uncaught: " + e.message);
    }
  }, true);
  window.addEventListener("unhandledrejection", (e) => {
    errors.push("unhandled rejection: " + String(e.reason));
  });
  document.addEventListener("securitypolicyviolation", (e) => {
    errors.push("content security policy: " + e.violatedDirective + " " + e.blockedURI);
  });
  window.addEventListener("load", () => {
    const verdict = {
      figures: 0, figures_decoded: 0, bad_figures: [],
      links: 0, links_landed: 0, bad_links: [],
      errors: errors,
    };
    const canvas = document.createElement("canvas");
    const context = canvas.getContext("2d", { willReadFrequently: true });
    document.querySelectorAll("img").forEach((img, i) => {
      verdict.figures += 1;
      let ok = img.complete && img.naturalWidth > 0 && img.naturalHeight > 0;
      if (ok) {
        // Drawing forces a full decode; a corrupt image draws nothing and throws no error,
        // so also read a pixel back.
        canvas.width = img.naturalWidth;
        canvas.height = img.naturalHeight;
        try {
          context.drawImage(img, 0, 0);
          ok = context.getImageData(0, 0, 1, 1).data.length === 4;
        } catch (err) {
          ok = false;
        }
      }
      if (ok) verdict.figures_decoded += 1;
      else verdict.bad_figures.push(img.alt || "image " + i);
    });
    document.querySelectorAll("nav a").forEach((a) => {
      verdict.links += 1;
      const href = a.getAttribute("href") || "";
      const id = decodeURIComponent(href.slice(1));
      const target = href.startsWith("#") ? document.getElementById(id) : null;
      a.click();
      const top = target ? target.getBoundingClientRect().top : NaN;
      const landed = target !== null
        && location.hash === href
        && document.querySelector(":target") === target
        && top > -2 && top < window.innerHeight;
      if (landed) verdict.links_landed += 1;
      else verdict.bad_links.push(href + " (top " + top + ")");
    });
    const pre = document.createElement("pre");
    pre.id = "fishdyn-browser-check";
    pre.textContent = JSON.stringify(verdict);
    document.body.appendChild(pre);
  });
})();
