/* The report page's style sheet and script, inline so the page needs no
 * network and no other file. */
#include "report_page.h"

#include "report_plot.h"

static const char page_style[] =
    "body{font-family:sans-serif;margin:14px 22px;color:#222;max-width:1240px}\n"
    "h1{font-size:21px;margin:0 0 8px}h2{font-size:17px;margin:14px 0 6px}\n"
    ".top{display:flex;flex-wrap:wrap;gap:22px;align-items:flex-start}\n"
    "figure{margin:0}figcaption{font-size:12px;color:#555}.anim{flex:none;max-width:100%}\n"
    "#scene{max-width:100%;height:auto;border:1px solid #ccc}\n"
    ".controls{display:flex;gap:10px;align-items:center;margin:6px 0}\n"
    "#step{flex:1}#stepno{min-width:7em;font-variant-numeric:tabular-nums}\n"
    "#info{white-space:pre-line;font-size:14px;min-height:2.8em}\n"
    ".summary{flex:1;min-width:360px}\n"
    "table.kv{font-size:14px;border-collapse:collapse}\n"
    "table.kv th{text-align:left;padding:3px 12px 3px 0;vertical-align:top;white-space:nowrap}\n"
    "table.kv td{padding:3px 0}\n"
    "table.grid{border-collapse:collapse;font-size:13px}\n"
    "table.grid td,table.grid th{border:1px solid #ccc;padding:2px 7px;text-align:left}\n"
    "tr.bad td{background:#fdd}b.ok{color:#1a7a1a}b.bad{color:#b00}\n"
    ".plots{display:flex;flex-wrap:wrap;gap:16px}\n"
    ".plots svg,.strobe svg{max-width:100%;height:auto}\n"
    ".tables{display:flex;flex-wrap:wrap;gap:28px;align-items:flex-start}\n"
    ".note{max-width:560px;padding:10px;border:1px dashed #999;color:#444}\n"
    "#errors{color:#b00;white-space:pre-wrap;border:2px solid #b00;padding:6px}\n"
    "@media print{.controls,figcaption{display:none}body{margin:0}"
    ".top,.plots{display:block}figure,svg{break-inside:avoid}}\n";

/* Runs first, so even an error in the page's own script is shown. */
static const char page_catcher[] =
    "window.amErrors=[];\n"
    "function amError(m){amErrors.push(String(m));var e=document.getElementById('errors');"
    "if(e){e.textContent=amErrors.join('\\n');e.hidden=false;}}\n"
    "window.addEventListener('error',function(ev){amError('error: '+ev.message+' ('+"
    "(ev.filename||'page')+':'+(ev.lineno||0)+')');});\n"
    "(function(){var ce=console.error;console.error=function(){"
    "amError(Array.prototype.join.call(arguments,' '));ce.apply(console,arguments);};})();\n";

static const char page_script[] =
    "(function(){\n"
    "var json=document.getElementById('frames');\n"
    "if(!json){document.body.setAttribute('data-ready','1');return;}\n"
    "var data=JSON.parse(json.textContent);\n"
    "var robot=document.getElementById('robot'),slider=document.getElementById('step'),\n"
    "    stepno=document.getElementById('stepno'),info=document.getElementById('info'),\n"
    "    play=document.getElementById('play'),cursor=document.getElementById('torque-cursor');\n"
    "var n=data.frames.length-1,timer=null;\n"
    "if(data.info.length!==data.frames.length)amError('frames and info differ in length');\n"
    "function show(i){i=Math.max(0,Math.min(n,Math.floor(i)||0));slider.value=i;\n"
    "  robot.innerHTML=data.frames[i];robot.setAttribute('data-step',i);\n"
    "  stepno.textContent='step '+i+' of '+n;info.textContent=data.info[i];\n"
    "  if(cursor){var d=cursor.dataset,x=+d.l+(i-d.x0)/(d.x1-d.x0)*(d.r-d.l);\n"
    "    cursor.setAttribute('x1',x);cursor.setAttribute('x2',x);}}\n"
    "function stop(){if(timer){clearInterval(timer);timer=null;}play.textContent='\\u25b6 play';}\n"
    "function start(){if(+slider.value>=n)show(0);\n"
    "  timer=setInterval(function(){if(+slider.value>=n)stop();else show(+slider.value+1);},350);\n"
    "  play.textContent='\\u275a\\u275a pause';}\n"
    "play.addEventListener('click',function(){if(timer)stop();else start();});\n"
    "slider.addEventListener('input',function(){stop();show(+slider.value);});\n"
    "document.addEventListener('keydown',function(e){\n"
    "  if(e.target===slider&&e.key!==' ')return;\n"
    "  if(e.key==='ArrowRight'){stop();show(+slider.value+1);e.preventDefault();}\n"
    "  else if(e.key==='ArrowLeft'){stop();show(+slider.value-1);e.preventDefault();}\n"
    "  else if(e.key===' '&&e.target.tagName!=='BUTTON'){if(timer)stop();else start();"
    "e.preventDefault();}});\n"
    "function fromHash(){var m=/step=(\\d+)/.exec(location.hash);if(m){stop();show(+m[1]);}}\n"
    "window.addEventListener('hashchange',fromHash);\n"
    "show(0);fromHash();\n"
    "document.body.setAttribute('data-ready','1');\n"
    "})();\n";

void am_page_head(FILE *f, const char *title)
{
    fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
               "<meta name=\"viewport\" content=\"width=device-width\">\n<title>amplan report: ");
    am_xml_text(f, title);
    fprintf(f, "</title>\n<style>\n%s</style>\n<script>\n%s</script>\n</head><body>\n",
            page_style, page_catcher);
}

void am_page_tail(FILE *f)
{
    fprintf(f, "<script>\n%s</script>\n</body></html>\n", page_script);
}
